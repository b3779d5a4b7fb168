#include "scenarios/flow_energy.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

namespace pstac::scenarios {

double energy_gradient(double force, double torque, double blade_radius, double helix_angle) {
  const double t = std::tan(std::fabs(helix_angle));
  if (!(blade_radius > 0.0) || !(t > 0.0))
    throw InputError("flow energy needs a blade radius > 0 and a helix angle != 0");
  return torque / (blade_radius * t) + force;
}

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LineFit f;
  const std::size_t n = std::min(x.size(), y.size());
  if (n < 2) return f;
  double sx = 0, sy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sx += x[i];
    sy += y[i];
  }
  const double mx = sx / n, my = sy / n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
  }
  if (!(sxx > 0.0)) return f;
  f.slope = sxy / sxx;
  f.intercept = my - f.slope * mx;
  f.valid = true;
  return f;
}

namespace {
double interp(const std::vector<double>& x, const std::vector<double>& y, double x0) {
  const bool rising = x.back() > x.front();
  for (std::size_t i = 1; i < x.size(); ++i) {
    const bool in = rising ? (x0 >= x[i - 1] && x0 <= x[i]) : (x0 <= x[i - 1] && x0 >= x[i]);
    if (in) {
      const double w = x[i] - x[i - 1];
      return w == 0.0 ? y[i] : y[i - 1] + (x0 - x[i - 1]) / w * (y[i] - y[i - 1]);
    }
  }
  return std::nan("");
}
} // namespace

double nrms_percent(const std::vector<double>& x, const std::vector<double>& y,
                    const std::vector<double>& xr, const std::vector<double>& yr) {
  if (x.size() < 2 || xr.size() < 2 || x.size() != y.size() || xr.size() != yr.size()) return -1;
  const double lo = std::max(std::min(x.front(), x.back()), std::min(xr.front(), xr.back()));
  const double hi = std::min(std::max(x.front(), x.back()), std::max(xr.front(), xr.back()));
  double ss = 0.0, rmin = INFINITY, rmax = -INFINITY;
  int n = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] < lo || x[i] > hi) continue;
    const double r = interp(xr, yr, x[i]);
    if (!std::isfinite(r)) continue;
    ss += (y[i] - r) * (y[i] - r);
    rmin = std::min(rmin, r);
    rmax = std::max(rmax, r);
    ++n;
  }
  if (n < 2 || !(rmax > rmin)) return -1;
  return 100.0 * std::sqrt(ss / n) / (rmax - rmin);
}

} // namespace pstac::scenarios
