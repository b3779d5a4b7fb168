// CLI11 set-up for pstac: options, scenario list in --help, usage errors as exit code 2.
#include "core/cli.hpp"

#include "pstac/build_info.hpp"

#include <CLI/CLI.hpp>
#include <streambuf>

namespace pstac {

namespace {

std::string scenario_footer(const ScenarioList& scenarios) {
  if (scenarios.empty()) return "";
  std::size_t width = 0;
  for (const auto& s : scenarios) width = std::max(width, s.first.size());
  std::string out = "Scenarios (set with [run] scenario = NAME):\n";
  for (const auto& [name, help] : scenarios)
    out += "  " + name + std::string(width - name.size() + 2, ' ') + help + "\n";
  out += "\nRun 'pstac --help-config NAME' for the sections and keys of a scenario.";
  return out;
}

} // namespace

std::optional<int> parse_cli(int argc, char** argv, const ScenarioList& scenarios, CliOptions& out,
                             std::ostream& out_stream, std::ostream& err_stream) {
  CLI::App app{"pstac: MPI discrete-element solver for particle-surface tribology.", "pstac"};
  app.footer(scenario_footer(scenarios));
  app.add_option("config", out.config_path, "The run's configuration file (INI)");
  app.add_option("--set", out.overrides,
                 "Override a config value, e.g. --set simulation.duration=2s (repeatable)")
      ->type_name("SECTION.KEY=VALUE")
      ->allow_extra_args(false)
      ->take_all();
  app.add_flag("--check", out.check, "Validate the config, print every value and exit");
  app.add_flag("-q,--quiet", out.quiet,
               "No set-up or progress lines: only the result, warnings and errors");
  app.add_option("--help-config", out.help_config,
                 "Print the sections and keys of a scenario and exit")
      ->type_name("SCENARIO");
  app.add_option("--write-config-reference", out.write_reference,
                 "Write the Markdown reference of every scenario's keys and exit")
      ->type_name("FILE.md");
  app.add_flag("-V,--version", out.version, "Print the version and build details and exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    out_stream << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    err_stream << "pstac: " << e.what() << "\nRun 'pstac --help' for usage.\n";
    return 2;
  }
  if (out.version) {
    out_stream << version_text() << "\n";
    return 0;
  }
  if (out.config_path.empty() && out.help_config.empty() && out.write_reference.empty()) {
    err_stream << "pstac: no configuration file given\nusage: pstac CONFIG.ini [--set "
                  "section.key=value]... [--check] [--quiet]\nRun 'pstac --help' for usage.\n";
    return 2;
  }
  for (const auto& o : out.overrides) {
    const auto eq = o.find('=');
    const auto dot = o.substr(0, eq == std::string::npos ? 0 : eq).rfind('.');
    if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 >= eq) {
      err_stream << "pstac: --set '" << o
                 << "': expected section.key=value (e.g. --set simulation.duration=2s)\n";
      return 2;
    }
  }
  return std::nullopt;
}

std::vector<int> petsc_option_tokens(const std::vector<std::string>& argv, std::string* joined) {
  std::vector<int> out;
  auto is_option = [](const std::string& t) {
    return t.size() > 2 && t[0] == '-' && t[1] != '-' && t.find('_') != std::string::npos;
  };
  for (std::size_t i = 1; i < argv.size(); ++i) {
    if (!is_option(argv[i])) continue;
    out.push_back(static_cast<int>(i));
    const bool has_value = i + 1 < argv.size() && !argv[i + 1].empty() && argv[i + 1][0] != '-' &&
                           !argv[i + 1].ends_with(".ini");
    if (has_value) out.push_back(static_cast<int>(++i));
  }
  if (joined) {
    joined->clear();
    for (int i : out) *joined += (joined->empty() ? "" : " ") + argv[i];
  }
  return out;
}

std::string version_text() {
  std::string out = std::string("pstac ") + build::version + " (git " + build::git_describe + ", " +
                    build::build_type + ", " + build::compiler + ")\n";
  out += std::string("  HDF5 ") + build::hdf5_version +
         (build::hdf5_parallel ? " (parallel)" : " (serial)") + ", PETSc " + build::petsc_version +
         ", CUDA " + (build::have_cuda ? build::cuda_version : "off");
  return out;
}

std::ostream& null_stream() {
  // A stream without a buffer sets badbit on every write and so writes nothing.
  static std::ostream sink(nullptr);
  return sink;
}

} // namespace pstac
