// Writers of the diagnosis report: diagnosis.md from diagnosis.json's document, residuals.csv.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pstac::studies {

// The Markdown report of a diagnosis document (the JSON that diagnosis.json holds).
std::string diagnosis_markdown(const nlohmann::json& doc);

// One row of residuals.csv: a measured point with the avatar's and the chosen model's values.
struct ResidualRow {
  std::string data, column, conditions; // conditions as "key=value;..." in SI
  double first_condition = 0;           // value of the first condition (for plots), SI
  std::size_t row = 0;
  bool held_out = false;
  double measured = 0, sigma = 0, avatar = 0, avatar_residual = 0, extended = 0,
         extended_residual = 0;
};
void write_residuals_csv(const std::filesystem::path& path, const std::vector<ResidualRow>& rows);

} // namespace pstac::studies
