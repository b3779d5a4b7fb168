// Small builders for schema keys, shared by every scenario's and module's schema.
#pragma once

#include "core/config/schema.hpp"

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace pstac::config {

inline KeySpec key(std::string name, Type type, Dim dim, std::string def, std::string help,
                   double lo = -std::numeric_limits<double>::infinity(),
                   double hi = std::numeric_limits<double>::infinity()) {
  KeySpec k;
  k.name = std::move(name);
  k.type = type;
  k.dim = dim;
  k.default_value = std::move(def);
  k.help = std::move(help);
  k.min = lo;
  k.max = hi;
  return k;
}

// A real-valued key of dimension `dim` in [lo, hi].
inline KeySpec real_key(std::string name, Dim dim, std::string def, std::string help,
                        double lo = -std::numeric_limits<double>::infinity(),
                        double hi = std::numeric_limits<double>::infinity()) {
  return key(std::move(name), Type::Real, dim, std::move(def), std::move(help), lo, hi);
}

// A key the user must give (no default).
inline KeySpec required(KeySpec k) {
  k.required = true;
  k.default_value.clear();
  return k;
}

inline KeySpec choice(std::string name, std::vector<std::string> choices, std::string def,
                      std::string help) {
  KeySpec k = key(std::move(name), Type::Choice, Dim::None, std::move(def), std::move(help));
  k.choices = std::move(choices);
  return k;
}

// A Path key whose file must exist (resolved relative to the config file that set it).
inline KeySpec existing_file(std::string name, std::string help) {
  KeySpec k = key(std::move(name), Type::Path, Dim::None, "", std::move(help));
  k.must_exist = true;
  return k;
}

} // namespace pstac::config
