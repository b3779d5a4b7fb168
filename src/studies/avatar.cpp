#include "studies/avatar.hpp"

#include <set>

namespace pstac::studies {

namespace {

bool is_material_section(const std::string& s) {
  return s.rfind("material.", 0) == 0 || s.rfind("contact.", 0) == 0;
}

} // namespace

std::string avatar_ini(const std::vector<const config::Config*>& sources,
                       const Replacements& calibrated, const std::vector<std::string>& notes,
                       const std::string& mark) {
  std::string out;
  for (const auto& n : notes) out += "# " + n + "\n";
  std::set<std::string> done;
  for (const config::Config* cfg : sources) {
    for (const auto& section : cfg->section_order_) {
      if (!is_material_section(section) || done.count(section)) continue;
      done.insert(section);
      out += "\n[" + section + "]\n";
      const auto rep = calibrated.find(section);
      std::set<std::string> written;
      for (const auto& key : cfg->key_order_.at(section)) {
        const config::Value& v = cfg->value(section, key);
        if (rep != calibrated.end() && rep->second.count(key)) {
          out += key + " = " + rep->second.at(key) + "   # " + mark + "\n";
          written.insert(key);
        } else if (!v.from_default) {
          out += key + " = " + v.text + "\n";
        }
      }
      if (rep != calibrated.end())
        for (const auto& [key, value] : rep->second)
          if (!written.count(key)) out += key + " = " + value + "   # " + mark + "\n";
    }
  }
  return out;
}

} // namespace pstac::studies
