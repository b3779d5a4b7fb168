#include "studies/energy_match.hpp"

#include "core/error.hpp"

#include <algorithm>

namespace pstac::studies {

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0) {
  if (x.empty() || x.size() != y.size()) throw RunError("interpolate: empty or ragged data");
  if (x.size() == 1) return y[0];
  const bool rising = x.back() > x.front();
  auto before = [&](double a, double b) { return rising ? a < b : a > b; };
  if (!before(x.front(), x0)) return y.front();
  if (!before(x0, x.back())) return y.back();
  for (std::size_t i = 1; i < x.size(); ++i)
    if (!before(x[i], x0)) {
      const double t = (x0 - x[i - 1]) / (x[i] - x[i - 1]);
      return y[i - 1] + t * (y[i] - y[i - 1]);
    }
  return y.back();
}

EnergyMatch match_energy(const scenarios::RheometerOutcome& sim, const io::MeasuredData& meas) {
  if (sim.height.size() < 2) throw RunError("rheometer run has fewer than 2 test samples");
  const std::vector<double> mh = meas.column("height", "m"),
                            me = meas.column("cumulative_energy", "J");
  const double sim_low = *std::min_element(sim.height.begin(), sim.height.end());
  const double meas_low = *std::min_element(mh.begin(), mh.end());
  EnergyMatch m;
  m.height = std::max(sim_low, meas_low);
  m.simulated = interpolate(sim.height, sim.energy, m.height);
  m.measured = interpolate(mh, me, m.height);
  if (!(m.measured > 0.0))
    throw InputError(meas.source_file + ": measured cumulative energy at the compared height is "
                                        "not positive");
  return m;
}

} // namespace pstac::studies
