// The [restart] from file of a DEM run: checked before anything is written, then read.
#pragma once

#include "core/config/config.hpp"
#include "dem/solver.hpp"

#include <filesystem>
#include <string>

namespace pstac::scenarios {

// The restart file ("" for none). Collective InputError naming [restart] from when it does not
// exist or lies in `run_dir` or below it, which the run would overwrite (a bare, relative or
// linked name included).
std::string check_restart_source(const config::Config& cfg, const std::filesystem::path& run_dir);

// Reads the checkpoint into the solver; a damaged file, or one from another set-up, is a
// collective InputError naming [restart] from and the file.
void read_restart(const config::Config& cfg, dem::Solver& solver, const std::string& restart);

} // namespace pstac::scenarios
