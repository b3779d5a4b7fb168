#include "mesh/height_probe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pstac::mesh {

std::vector<double> surface_heights(const TriMesh& mesh, const dem::ProfileGrid& g) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> h(g.size(), nan);
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Tri& tri = mesh.triangle(t);
    const Vec3 &a = mesh.vertex(tri[0]), &b = mesh.vertex(tri[1]), &c = mesh.vertex(tri[2]);
    const double det = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
    if (std::fabs(det) < 1e-30) continue; // vertical in the xy projection
    const double lox = std::min({a.x, b.x, c.x}), hix = std::max({a.x, b.x, c.x});
    const double loy = std::min({a.y, b.y, c.y}), hiy = std::max({a.y, b.y, c.y});
    const int i0 = std::max(0, static_cast<int>(std::floor((lox - g.x0) / g.dx - 0.5)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((hix - g.x0) / g.dx - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor((loy - g.y0) / g.dy - 0.5)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((hiy - g.y0) / g.dy - 0.5)));
    // Points on a shared edge belong to both triangles: a relative tolerance keeps them
    // from falling through the crack between two triangles.
    const double tol = 1e-12;
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const double px = g.x(i), py = g.y(j);
        const double u = ((px - a.x) * (c.y - a.y) - (c.x - a.x) * (py - a.y)) / det;
        const double v = ((b.x - a.x) * (py - a.y) - (px - a.x) * (b.y - a.y)) / det;
        if (u < -tol || v < -tol || u + v > 1.0 + tol) continue;
        const double z = a.z + u * (b.z - a.z) + v * (c.z - a.z);
        double& k = h[static_cast<std::size_t>(j) * g.nx + i];
        if (std::isnan(k) || z > k) k = z;
      }
  }
  return h;
}

} // namespace pstac::mesh
