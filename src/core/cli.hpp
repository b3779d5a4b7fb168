// Command-line parsing for the pstac executable (CLI11), kept in pstac_core for unit tests.
#pragma once

#include <iostream>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pstac {

struct CliOptions {
  std::string config_path;
  std::vector<std::string> overrides; // --set section.key=value, in command-line order
  bool check = false;                 // validate, print the effective config, exit
  bool quiet = false;
  std::string help_config;     // --help-config SCENARIO
  std::string write_reference; // --write-config-reference FILE.md
  bool version = false;
};

// Scenario name and one-line help, listed by --help.
using ScenarioList = std::vector<std::pair<std::string, std::string>>;

// Parses argv into `out`. Returns an exit code when the program should stop now: 0 after
// --help or --version (printed to `out_stream`), 2 after a usage error (printed to
// `err_stream`). Returns nullopt when the run should go on. Under MPI, call it on every
// rank and pass streams that discard output on ranks other than 0 (see null_stream()).
std::optional<int> parse_cli(int argc, char** argv, const ScenarioList& scenarios, CliOptions& out,
                             std::ostream& out_stream = std::cout,
                             std::ostream& err_stream = std::cerr);

// PETSc options on pstac's command line, passed through to PETSc's options database: every
// token that starts with one '-' and holds an '_' (-ksp_monitor, -pc_type), with the value
// after it when that neither starts with '-' nor ends in .ini. Returns the indices (into argv)
// of those tokens and values; `joined` gets them as one string ("-pc_type hypre -ksp_monitor").
std::vector<int> petsc_option_tokens(const std::vector<std::string>& argv, std::string* joined);

// "pstac 0.1.0 (git abc123, Release, GNU 12.2.0; HDF5 1.10.8 parallel; PETSc none; CUDA none)".
std::string version_text();

// A stream that drops everything written to it.
std::ostream& null_stream();

} // namespace pstac
