#include "dem/layer_metrics.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pstac::dem {

ProfileGrid ProfileGrid::covering(double x0, double x1, double y0, double y1, double spacing,
                                  double period_y) {
  if (!(x1 > x0) || !(y1 > y0) || !(spacing > 0.0))
    throw InputError("profile grid: needs x1 > x0, y1 > y0 and spacing > 0");
  ProfileGrid g;
  g.x0 = x0;
  g.y0 = y0;
  g.nx = std::max(1, static_cast<int>(std::lround((x1 - x0) / spacing)));
  g.ny = std::max(1, static_cast<int>(std::lround((y1 - y0) / spacing)));
  g.dx = (x1 - x0) / g.nx;
  g.dy = (y1 - y0) / g.ny;
  g.period_y = period_y;
  return g;
}

std::vector<double> top_surface(const ProfileGrid& g, const std::vector<double>& base,
                                const std::vector<Vec3>& x, const std::vector<double>& radius) {
  if (base.size() != g.size()) throw RunError("top_surface: base map of the wrong size");
  std::vector<double> top = base;
  auto cover = [&](const Vec3& c, double r) {
    // Cells whose centre can lie within r of c horizontally.
    const int i0 = std::max(0, static_cast<int>(std::floor((c.x - r - g.x0) / g.dx - 0.5)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((c.x + r - g.x0) / g.dx - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor((c.y - r - g.y0) / g.dy - 0.5)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((c.y + r - g.y0) / g.dy - 0.5)));
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double ex = g.x(i) - c.x, ey = g.y(j) - c.y, d2 = r * r - ex * ex - ey * ey;
        if (d2 < 0.0) continue;
        double& t = top[static_cast<std::size_t>(j) * g.nx + i];
        t = std::max(t, c.z + std::sqrt(d2));
      }
  };
  for (std::size_t k = 0; k < x.size(); ++k) {
    cover(x[k], radius[k]);
    if (g.period_y > 0.0) {
      cover(x[k] + Vec3{0.0, g.period_y, 0.0}, radius[k]);
      cover(x[k] - Vec3{0.0, g.period_y, 0.0}, radius[k]);
    }
  }
  return top;
}

LayerMetrics layer_metrics(const ProfileGrid& g, const std::vector<double>& base,
                           const std::vector<double>& top, const std::vector<Vec3>& x,
                           const std::vector<double>& radius, const std::vector<double>& mass,
                           double speed) {
  if (base.size() != g.size() || top.size() != g.size())
    throw RunError("layer_metrics: maps of the wrong size");
  LayerMetrics m;
  const double n = static_cast<double>(g.size());
  long covered = 0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    m.b_avg += base[k];
    m.h_avg += top[k];
    if (top[k] > base[k]) ++covered;
  }
  m.b_avg /= n;
  m.h_avg /= n;
  m.coverage = covered / n;
  double s2 = 0.0;
  for (double h : top) s2 += (h - m.h_avg) * (h - m.h_avg);
  m.roughness = std::sqrt(s2 / n);
  m.thk_avg = m.h_avg - m.b_avg;
  const double x1 = g.x0 + g.nx * g.dx, y1 = g.y0 + g.ny * g.dy;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k].x < g.x0 || x[k].x >= x1 || x[k].y < g.y0 || x[k].y >= y1) continue;
    m.mass += mass[k];
    m.volume += 4.0 / 3.0 * M_PI * radius[k] * radius[k] * radius[k];
    ++m.particles;
  }
  m.throughput = speed * m.thk_avg;
  const double area = (x1 - g.x0) * (y1 - g.y0);
  m.porosity = m.thk_avg > 0.0 ? 1.0 - m.volume / (area * m.thk_avg)
                               : std::numeric_limits<double>::quiet_NaN();
  return m;
}

} // namespace pstac::dem
