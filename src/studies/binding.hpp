// Binding of a measured-data series to a scenario: which config key each condition column
// sets and which scenario output each measured column is compared with.
#pragma once

#include "core/config/config.hpp"
#include "io/measured_data.hpp"
#include "scenarios/registry.hpp"

#include <string>
#include <vector>

namespace pstac::studies {

struct ConditionBinding {
  std::string column; // condition column of the measured file
  int index = -1;     // its index in MeasuredData::columns
  std::string key;    // "impact.angle": the config key it sets (SI value)
  double factor = 1;  // the key is set to factor * the column's value ("COL:key*2.5")
};

// The first binding of each measured column the conditions read, in binding order: one per
// condition column (a column may set several keys).
std::vector<const ConditionBinding*>
distinct_conditions(const std::vector<ConditionBinding>& conditions);

// "key=value" (factor applied, SI, full precision) for one condition at a column value.
std::string condition_override(const ConditionBinding& c, double column_value);

struct CompareBinding {
  std::string column; // measured column
  int index = -1;
  int sigma_index = -1; // its NAME_u column (required: the diagnosis needs the scatter)
  std::string output;   // scenario output it is compared with
};

// One measured data set and its binding; everything checked on construction.
struct BoundData {
  std::string name;        // [data.NAME]
  std::string config_path; // the scenario config the avatar runs at these conditions
  std::string scenario;    // the scenario of that config
  config::Config base;     // that config as loaded, without conditions
  const scenarios::ScenarioInfo* info = nullptr;
  io::MeasuredData data;
  std::vector<ConditionBinding> conditions;
  std::vector<CompareBinding> compare;
  int replicates = 1;        // simulation runs per row (chaotic experiments: > 1)
  std::string replicate_key; // integer key varied between replicates (e.g. simulation.seed)

  std::size_t rows() const { return data.rows.size(); }
  // "impact.angle=0.17453..." for every condition of a row, in SI.
  std::vector<std::string> row_overrides(std::size_t row) const;
};

// Splits "a:b, c:d" into pairs; throws InputError naming `where` for an item without ':'.
std::vector<std::pair<std::string, std::string>> parse_pairs(const std::string& text,
                                                             const std::string& where);
// Splits a comma-separated list, trimming blanks; empty items are dropped.
std::vector<std::string> split_list(const std::string& text, char sep = ',');
std::string trim_text(const std::string& s);

// The key's spec in a scenario schema ("contact.glass.plate.kt_ratio": family sections
// matched by instance), or nullptr when the scenario has no such key.
const config::KeySpec* find_key_spec(const config::Schema& schema, const std::string& dotted);
// Throws InputError `where: ...` unless `dotted` names a key of `scenario`'s schema.
const config::KeySpec& require_key(const std::string& scenario, const std::string& dotted,
                                   const std::string& where);

// "COLUMN:section.key, ..." against the file's columns and the scenario's schema: the column
// must exist, the key be a real number of `scenario` and the column's unit of the key's kind.
// A column may set several keys, each scaled by a positive factor ("d:insert.bed.diameter,
// d:insert.sheet.radius*10" keeps a geometry similar as the bead size changes).
std::vector<ConditionBinding> bind_conditions(const io::MeasuredData& data,
                                              const std::string& conditions,
                                              const std::string& scenario,
                                              const std::string& where);

// Reads the measured file and checks the binding against the scenario of `config_path`:
// unknown columns, keys or outputs, a column whose unit is not of its key's or output's kind,
// a compared column without uncertainty. `where` names the [data.NAME] section.
BoundData bind_data(const std::string& name, const std::string& measured_file,
                    const std::string& config_path, const std::string& conditions,
                    const std::string& compare, int replicates, const std::string& replicate_key,
                    const std::string& where, MPI_Comm comm);

} // namespace pstac::studies
