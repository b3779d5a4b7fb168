// The "virtual avatar": a material INI (like config/materials/*.ini) written by a calibration.
#pragma once

#include "core/config/config.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace pstac::studies {

// Calibrated values that replace what the base configs had: "contact.glass.glass" ->
// {"friction" -> "0.312"}.
using Replacements = std::map<std::string, std::map<std::string, std::string>>;

// INI text with every [material.*] and [contact.*.*] section of `sources` (first source that
// has a section wins; only keys the user set, as written), with `calibrated` keys replaced
// and marked with a comment `# MARK`, after a comment header `notes` (one line each).
std::string avatar_ini(const std::vector<const config::Config*>& sources,
                       const Replacements& calibrated, const std::vector<std::string>& notes,
                       const std::string& mark = "calibrated");

} // namespace pstac::studies
