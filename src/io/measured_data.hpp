// Reader for measured bench data: CSV with units in the header and a metadata block.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace pstac::io {

// One column as read: `name [unit]` in the header; values are stored in SI.
struct MeasuredColumn {
  std::string name;
  std::string unit;     // as written
  std::string si_unit;  // what the values are in after conversion
  double to_si = 1.0;   // factor applied on reading
  int uncertainty = -1; // index of the column holding this column's uncertainty, or -1
};

// A measured data set (docs/measured-data.md): metadata, conditions in SI, columns in SI.
struct MeasuredData {
  std::string source_file;
  std::string experiment;                             // e.g. "ft4_downward", "repose_angle"
  std::map<std::string, std::string> meta;            // every "# key: value" line, as written
  std::map<std::string, double> conditions;           // "# condition NAME: value unit", in SI
  std::map<std::string, std::string> condition_units; // SI unit of each condition
  long replicates = 0;
  std::vector<MeasuredColumn> columns;
  std::vector<std::vector<double>> rows; // SI

  bool has(const std::string& column) const;
  // Column values in SI; throws InputError naming the file when the column is absent.
  std::vector<double> column(const std::string& name) const;
  // The same, refusing a column whose unit is not of the kind `si_unit` names (J for an
  // energy: a column in N is an InputError naming the file, the column and both units).
  std::vector<double> column(const std::string& name, const std::string& si_unit) const;
  // Per-point uncertainty of a column (same unit; from its NAME_u column); empty if none.
  std::vector<double> uncertainty(const std::string& name) const;
  // A condition in SI; throws InputError naming the file when it is absent.
  double condition(const std::string& name) const;
};

// Conversion of a column or condition unit to SI: factor and SI name, e.g. "mJ" -> 1e-3, "J".
// Returns false for a unit it does not know.
bool unit_to_si(const std::string& unit, double& factor, std::string& si_name);

// Throws InputError "file:line: ..." for a missing format line, experiment, source or
// replicate count, an unknown unit, an uncertainty column without its quantity, a bad number.
MeasuredData read_measured_data(const std::filesystem::path& path);
MeasuredData parse_measured_data(std::string_view text, std::string_view source);

} // namespace pstac::io
