#include "scenarios/restart_source.hpp"

#include "core/error.hpp"
#include "io/checkpoint.hpp"

namespace pstac::scenarios {

namespace {

// Whether `file` lies in `folder` or below it (both resolved: relative, bare or linked names).
bool lies_within(const std::filesystem::path& file, const std::filesystem::path& folder) {
  std::error_code ec;
  const auto f = std::filesystem::weakly_canonical(std::filesystem::absolute(file, ec), ec);
  const auto d = std::filesystem::weakly_canonical(std::filesystem::absolute(folder, ec), ec);
  if (ec) return false;
  for (auto p = f.parent_path(); !p.empty(); p = p.parent_path()) {
    if (p == d) return true;
    if (p == p.root_path()) break;
  }
  return false;
}

} // namespace

std::string check_restart_source(const config::Config& cfg, const std::filesystem::path& run_dir) {
  const std::string restart = cfg.string("restart", "from");
  if (!restart.empty()) {
    const std::string at = cfg.where("restart", "from") + " = " + restart;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(restart, ec))
      throw CollectiveInputError(at + ": no such file");
    if (lies_within(restart, run_dir))
      throw CollectiveInputError(
          at + " is in the run directory [output] dir = " + run_dir.string() +
          ", which the restarted run would overwrite: give another [output] dir");
  }
  return restart;
}

void read_restart(const config::Config& cfg, dem::Solver& solver, const std::string& restart) {
  try {
    io::read_checkpoint(solver, restart);
  } catch (const RunError& e) { // the same on every rank: a bad file is an input error
    throw CollectiveInputError(cfg.where("restart", "from") + ": " + e.what());
  }
}

} // namespace pstac::scenarios
