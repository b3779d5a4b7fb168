// Scenario "pile": pour particles on a plate and measure the angle of repose.
#pragma once

#include "dem/repose_angle.hpp"
#include "scenarios/registry.hpp"

#include <string>

namespace pstac::scenarios {

const config::Schema& pile_schema();
int pile_run(const config::Config& cfg, const RunContext& ctx);
// --check: builds the run's set-up (check_dem), writes nothing.
int pile_check(const config::Config& cfg, const RunContext& ctx);

// One pile run with its measurement, for studies: writes the same run directory as pile_run
// and returns the repose result on every rank (the profile only on rank 0), so that a study
// deciding on it takes the same branch everywhere.
struct PileOutcome {
  dem::ReposeResult repose;
  double pile_mass = 0.0; // mass of the particles in the pile (settled, above the base, free)
  double wall_seconds = 0.0;
  std::string dir;
};
PileOutcome pile_experiment(const config::Config& cfg, const RunContext& ctx);

} // namespace pstac::scenarios
