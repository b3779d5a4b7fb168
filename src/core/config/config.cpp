// Config accessors: typed look-ups that name the section and key when something is missing.
#include "core/config/config.hpp"

#include "core/error.hpp"

#include <stdexcept>

namespace pstac::config {

namespace {

// Asking for the wrong type is a bug in the caller, not in the user's file.
const Value& typed(const Config& cfg, const std::string& section, const std::string& key,
                   std::initializer_list<Type> allowed, const char* accessor) {
  const Value& v = cfg.value(section, key);
  for (Type t : allowed)
    if (v.type == t) return v;
  throw std::logic_error("Config::" + std::string(accessor) + "(\"" + section + "\", \"" + key +
                         "\"): the key is of type " + type_name(v.type));
}

} // namespace

const Value& Config::value(const std::string& section, const std::string& key) const {
  const auto s = values_.find(section);
  if (s == values_.end())
    throw InputError(source_file_ + ": no section [" + section + "] (needed for key '" + key +
                     "')");
  const auto k = s->second.find(key);
  if (k == s->second.end())
    throw InputError(source_file_ + ": [" + section + "] " + key +
                     " is not set and has no default");
  return k->second;
}

double Config::real(const std::string& section, const std::string& key) const {
  return typed(*this, section, key, {Type::Real, Type::Integer}, "real").real;
}

double Config::real_or(const std::string& section, const std::string& key, double derived) const {
  const double v = real(section, key);
  return v > 0.0 ? v : derived;
}

long long Config::integer(const std::string& section, const std::string& key) const {
  return typed(*this, section, key, {Type::Integer}, "integer").integer;
}

bool Config::boolean(const std::string& section, const std::string& key) const {
  return typed(*this, section, key, {Type::Bool}, "boolean").boolean;
}

const std::string& Config::string(const std::string& section, const std::string& key) const {
  return value(section, key).str;
}

Vec3 Config::vec3(const std::string& section, const std::string& key) const {
  return typed(*this, section, key, {Type::Vec3}, "vec3").vec;
}

bool Config::has(const std::string& section, const std::string& key) const {
  const auto s = values_.find(section);
  return s != values_.end() && s->second.count(key) > 0;
}

bool Config::user_set(const std::string& section, const std::string& key) const {
  return has(section, key) && !value(section, key).from_default;
}

std::string Config::where(const std::string& section, const std::string& key) const {
  std::string at = source_file();
  if (user_set(section, key)) {
    const Location& w = value(section, key).where;
    if (!w.file.empty()) at = w.file;
    if (w.line > 0) at += ":" + std::to_string(w.line);
  }
  return at + ": [" + section + "] " + key;
}

std::vector<std::string> Config::instances(const std::string& family) const {
  const auto it = instances_.find(family);
  return it == instances_.end() ? std::vector<std::string>{} : it->second;
}

bool Config::has_section(const std::string& section) const {
  return values_.count(section) > 0;
}

bool Config::section_given(const std::string& section) const {
  return given_sections_.count(section) > 0;
}

} // namespace pstac::config
