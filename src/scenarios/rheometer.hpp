// Scenario "rheometer": virtual FT4 downward test; blade force, torque and flow energy (eq. 6.5).
#pragma once

#include "scenarios/registry.hpp"

#include <string>
#include <vector>

namespace pstac::scenarios {

const config::Schema& rheometer_schema();
int rheometer_run(const config::Config& cfg, const RunContext& ctx);
// --check: builds the run's set-up (check_dem), writes nothing.
int rheometer_check(const config::Config& cfg, const RunContext& ctx);

// The test part of one run, on every rank: samples from the blade tip entering the powder to
// the end of the test, ordered by time (height falling).
struct RheometerOutcome {
  std::vector<double> height;   // blade tip (lowest point) above the vessel floor (m)
  std::vector<double> force;    // axial force of the powder on the blade, F (N, + resists)
  std::vector<double> torque;   // axial torque of the powder on the blade, T (N m, + resists)
  std::vector<double> gradient; // dE/dh = T / (R tan|alpha|) + F (J/m)
  std::vector<double> energy;   // cumulative flow energy from the start of the test (J)
  double total_energy = 0.0;    // J
  double wall_seconds = 0.0;
  std::string dir;
};
RheometerOutcome rheometer_experiment(const config::Config& cfg, const RunContext& ctx);

} // namespace pstac::scenarios
