// Scenario registry: each scenario's name, help, config schema and run function.
#pragma once

#include "core/config/config.hpp"
#include "core/config/schema.hpp"

#include <map>
#include <mpi.h>
#include <string>
#include <vector>

namespace pstac::scenarios {

struct RunContext {
  MPI_Comm comm = MPI_COMM_WORLD;
  bool quiet = false;  // -q: no set-up or progress lines; the result line stays
  bool nested = false; // a study's inner run: not even the result line
  std::vector<std::string> command_line;
};

// One scalar result a scenario hands to studies (the diagnosis compares measured columns with
// them): its name, dimension (the SI unit a measured column must convert to) and meaning.
struct OutputSpec {
  std::string name;
  config::Dim dim = config::Dim::None;
  std::string help;
};

// Scalar results of one run, in SI, by OutputSpec name. NaN: not defined for this run.
using Outputs = std::map<std::string, double>;

struct ScenarioInfo {
  std::string name;
  std::string help;
  const config::Schema& (*schema)();
  // Runs the scenario; returns the process exit code. Throws InputError/RunError.
  int (*run)(const config::Config& cfg, const RunContext& ctx);
  // Scenarios that studies can measure: the outputs, and a run that returns them on every rank
  // of ctx.comm (writing only what its config asks for). Empty / null for studies.
  std::vector<OutputSpec> outputs = {};
  Outputs (*measure)(const config::Config& cfg, const RunContext& ctx) = nullptr;
  // pstac --check beyond the config's syntax: builds what a run builds short of running it,
  // writes nothing, returns the exit code (null: the config's check is all there is).
  int (*check)(const config::Config& cfg, const RunContext& ctx) = nullptr;

  const OutputSpec* output(const std::string& wanted) const; // nullptr when unknown
};

// Every registered scenario: this library's own (pile, rheometer, impact), then whatever was
// added (the studies, by studies::register_studies() from the application).
const std::vector<ScenarioInfo>& all();
// Adds a scenario or study to the registry (replacing one of the same name). Not thread-safe:
// call before any lookup, as main() does.
void add_scenario(ScenarioInfo info);
const ScenarioInfo* find(const std::string& name);
// SchemaLookup for config::load.
const config::Schema* schema_of(const std::string& name);

} // namespace pstac::scenarios
