// Comparison of a simulated and a measured cumulative flow energy at the same blade height.
#pragma once

#include "io/measured_data.hpp"
#include "scenarios/rheometer.hpp"

#include <vector>

namespace pstac::studies {

struct EnergyMatch {
  double height = 0.0;    // blade height above the floor where both are compared (m)
  double simulated = 0.0; // J
  double measured = 0.0;  // J
};

// Linear interpolation of y(x) at x0 for x monotone (rising or falling); clamps at the ends.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0);

// Both curves count energy from their first row (the blade entering the powder). They are
// compared at the lower of the two curves' deepest heights that both reach: the deepest
// height the simulation reached, unless the measurement stops higher. The measured file needs
// columns `height` and `cumulative_energy` (docs/measured-data.md).
EnergyMatch match_energy(const scenarios::RheometerOutcome& sim, const io::MeasuredData& meas);

} // namespace pstac::studies
