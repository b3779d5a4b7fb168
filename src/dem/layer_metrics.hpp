// Spread-layer metrics of a virtual profilometer (thesis eqs. 7.10-7.16): b, h, thk, Ms, Qs, Rq, Φ.
#pragma once

#include "core/vec3.hpp"

#include <vector>

namespace pstac::dem {

// Sample points at the cell centres (x0 + (i + ½) dx, y0 + (j + ½) dy) of the sampling region
// [x0, x1] × [y0, y1] cut into nx × ny cells. With period_y > 0 the particles' images across y
// (a periodic strip) count too.
struct ProfileGrid {
  double x0 = 0.0, y0 = 0.0, dx = 0.0, dy = 0.0;
  int nx = 0, ny = 0;
  double period_y = 0.0;

  // The region cut into cells of about `spacing` (at least one each way).
  static ProfileGrid covering(double x0, double x1, double y0, double y1, double spacing,
                              double period_y = 0.0);
  std::size_t size() const { return static_cast<std::size_t>(nx) * ny; }
  double x(int i) const { return x0 + (i + 0.5) * dx; }
  double y(int j) const { return y0 + (j + 0.5) * dy; }
};

// The height the profilometer reads at each sample point (index j * nx + i): the highest point
// of any sphere above it, or base[k] (the substrate there, read before the pass) where that is
// higher or no sphere covers the point. A point stylus: no tip radius.
std::vector<double> top_surface(const ProfileGrid& grid, const std::vector<double>& base,
                                const std::vector<Vec3>& x, const std::vector<double>& radius);

struct LayerMetrics {
  double b_avg = 0.0;   // mean substrate height (eq. 7.10)
  double h_avg = 0.0;   // mean top-surface height (7.11)
  double thk_avg = 0.0; // h_avg - b_avg (7.12)
  double mass = 0.0;    // Ms: particles whose centre lies in the region (7.13)
  double volume = 0.0;  // their solid volume
  long particles = 0;
  double throughput = 0.0; // Qs = U thk_avg (7.14), volume per time and width
  double roughness = 0.0;  // Rq of the top surface about h_avg (7.15)
  double porosity = 0.0;   // Φ = 1 - volume / (Lx Ly thk_avg) (7.16), a fraction
  double coverage = 0.0;   // fraction of sample points where a particle is above the base
};

// Metrics of the layer from the base and top maps and the particles; `speed` is the
// spreader's translation speed U. The mass and volume count particles by their centre inside
// the region; Φ uses their volume, so mixed materials need no single density. A layer with
// thk_avg <= 0 gets porosity NaN.
LayerMetrics layer_metrics(const ProfileGrid& grid, const std::vector<double>& base,
                           const std::vector<double>& top, const std::vector<Vec3>& x,
                           const std::vector<double>& radius, const std::vector<double>& mass,
                           double speed);

} // namespace pstac::dem
