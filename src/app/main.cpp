// pstac entry point: parse the command line, load the config on all ranks, run the scenario.
#include "core/cli.hpp"
#include "core/config/config.hpp"
#include "core/error.hpp"
#include "core/mpi_guard.hpp"
#include "scenarios/registry.hpp"
#include "studies/registration.hpp"
#ifdef PSTAC_WITH_CFD
#include "cfd/petsc_session.hpp"
#include "cfd/registration.hpp"
#include "coupling/registration.hpp"
#endif

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mpi.h>
#include <string>

namespace {

std::vector<std::string> command_line(int argc, char** argv) {
  return {argv, argv + argc};
}

int run(int argc, char** argv) {
  using namespace pstac;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  studies::register_studies(); // the application assembles the registry (DESIGN.md)
#ifdef PSTAC_WITH_CFD
  cfd::register_cfd();
  coupling::register_coupled();
#endif

  std::vector<std::pair<std::string, std::string>> names;
  for (const auto& s : scenarios::all()) names.emplace_back(s.name, s.help);
  CliOptions opt;
  // PETSc options (-ksp_monitor, -pc_type hypre) are PETSc's, not CLI11's: the CFD solver
  // reads them from the command line that the run context keeps.
  const std::vector<std::string> all_args = command_line(argc, argv);
  const std::vector<int> petsc_tokens = petsc_option_tokens(all_args, nullptr);
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i)
    if (std::find(petsc_tokens.begin(), petsc_tokens.end(), i) == petsc_tokens.end())
      args.push_back(argv[i]);
  // Help and version are printed by rank 0 only; every rank parses the same argv.
  if (auto code =
          parse_cli(static_cast<int>(args.size()), args.data(), names, opt,
                    rank == 0 ? std::cout : null_stream(), rank == 0 ? std::cerr : null_stream()))
    return *code;

  if (!opt.help_config.empty() || !opt.write_reference.empty()) {
    if (rank == 0) {
      if (!opt.help_config.empty()) {
        const auto* s = scenarios::find(opt.help_config);
        if (!s) {
          std::fprintf(stderr, "pstac: unknown scenario '%s'\n", opt.help_config.c_str());
          return 2;
        }
        std::fputs(config::schema_help_text(s->schema()).c_str(), stdout);
      }
      if (!opt.write_reference.empty()) {
        std::vector<const config::Schema*> schemas;
        for (const auto& s : scenarios::all()) schemas.push_back(&s.schema());
        std::ofstream out(opt.write_reference);
        out << config::reference_markdown(schemas);
        if (!out) {
          std::fprintf(stderr, "pstac: cannot write %s\n", opt.write_reference.c_str());
          return 1;
        }
      }
    }
    return 0;
  }

  // load() raises the same error on every rank after its broadcast: mark it collective so
  // that it is printed once and no rank aborts the others.
  const config::Config cfg = [&] {
    try {
      std::vector<std::string> known;
      for (const auto& s : scenarios::all()) known.push_back(s.name);
      return config::load(opt.config_path, opt.overrides, &scenarios::schema_of, known,
                          MPI_COMM_WORLD);
    } catch (const InputError& e) {
      throw CollectiveInputError(e.what());
    }
  }();
  // An empty [output] dir would scatter the results into the working folder.
  if (cfg.has("output", "dir") && cfg.string("output", "dir").empty())
    throw CollectiveInputError(cfg.where("output", "dir") +
                               " is empty: name a folder for the results (. for the working "
                               "folder)");
  const auto* scenario = scenarios::find(cfg.scenario());
  scenarios::RunContext ctx{
      .comm = MPI_COMM_WORLD, .quiet = opt.quiet, .command_line = command_line(argc, argv)};
  if (opt.check) {
    if (rank == 0) std::fputs(cfg.describe().c_str(), stdout);
    // Then what a run would build (files it reads, particles, time step), when the scenario
    // can: an error there is the run's error, before any step.
    const int code = scenario->check ? scenario->check(cfg, ctx) : 0;
    if (rank == 0 && code == 0)
      std::printf("%s: valid configuration for scenario '%s'%s\n", opt.config_path.c_str(),
                  cfg.scenario().c_str(),
                  scenario->check ? " (its set-up built)" : " (keys and values checked)");
    return code;
  }
  return scenario->run(cfg, ctx);
}

} // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  // Any exception on any rank ends the whole job: the message is printed by the rank that
  // saw it (prefixed with its rank when several run), and MPI_Abort stops the others so that
  // no rank waits forever in a collective.
  const int code = pstac::guarded_main(MPI_COMM_WORLD, [&] { return run(argc, argv); });
#ifdef PSTAC_WITH_CFD
  pstac::cfd::finalize_petsc(); // PETSc ends before MPI does
#endif
  MPI_Finalize();
  return code;
}
