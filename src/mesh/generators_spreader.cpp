#include "mesh/generators_spreader.hpp"

#include "core/error.hpp"
#include "mesh/generators_solids.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace pstac::mesh {

namespace {

// Counter-clockwise in the (x, z) plane (x right, z up), bottom at z = 0, centred on x = 0.
std::vector<std::pair<double, double>> blade_profile(const BladeSpec& s) {
  const double t = s.thickness, h = s.height, w = 0.5 * t;
  std::vector<std::pair<double, double>> p;
  switch (s.edge) {
  case BladeEdge::Flat:
    p = {{-w, 0.0}, {w, 0.0}};
    break;
  case BladeEdge::Round:
    if (!(h > w)) throw InputError("blade: a rounded edge needs height > thickness / 2");
    for (int k = 0; k <= s.n_round; ++k) {
      const double a = M_PI + M_PI * k / s.n_round; // left, through the bottom, to the right
      p.push_back({w * std::cos(a), w + w * std::sin(a)});
    }
    break;
  case BladeEdge::Chamfer: {
    if (!(s.chamfer_angle > 0.0 && s.chamfer_angle < 0.5 * M_PI))
      throw InputError("blade: chamfer_angle must lie in (0, 90) deg");
    const double rise = t * std::tan(s.chamfer_angle);
    if (!(rise < h)) throw InputError("blade: the chamfer is taller than the blade");
    p = {{-w, 0.0}, {w, rise}};
    break;
  }
  }
  p.push_back({w, h});
  p.push_back({-w, h});
  return p;
}

} // namespace

TriMesh make_blade(const BladeSpec& s) {
  if (!(s.thickness > 0.0 && s.height > 0.0 && s.length > 0.0))
    throw InputError("blade: thickness, height and length must be > 0");
  if (s.n_round < 2) throw InputError("blade: needs n_round >= 2");
  const auto prof = blade_profile(s);
  const int n = static_cast<int>(prof.size());
  const int ny =
      s.n_length > 0 ? s.n_length : std::max(1, static_cast<int>(std::ceil(s.length / s.height)));
  std::vector<Vec3> v;
  for (int j = 0; j <= ny; ++j) {
    const double y = s.bottom_center.y - 0.5 * s.length + s.length * j / ny;
    for (const auto& [x, z] : prof) v.push_back({s.bottom_center.x + x, y, s.bottom_center.z + z});
  }
  // Cap centres (the profile is convex, so a fan from its centroid covers it).
  double cx = 0.0, cz = 0.0;
  for (const auto& [x, z] : prof) {
    cx += x / n;
    cz += z / n;
  }
  const int c0 = static_cast<int>(v.size());
  v.push_back({s.bottom_center.x + cx, s.bottom_center.y - 0.5 * s.length, s.bottom_center.z + cz});
  v.push_back({s.bottom_center.x + cx, s.bottom_center.y + 0.5 * s.length, s.bottom_center.z + cz});
  auto id = [&](int k, int j) { return j * n + (k % n); };
  std::vector<Tri> tris;
  for (int j = 0; j < ny; ++j)
    for (int k = 0; k < n; ++k) {
      // Profile edge k -> k+1 is counter-clockwise, so its outward side faces away from the
      // interior: wind the quad (a, c, b), (a, d, c) for an outward normal.
      const int a = id(k, j), b = id(k + 1, j), c = id(k + 1, j + 1), d = id(k, j + 1);
      tris.push_back({a, c, b});
      tris.push_back({a, d, c});
    }
  for (int k = 0; k < n; ++k) {
    tris.push_back({c0, id(k, 0), id(k + 1, 0)});       // y min: normal -y
    tris.push_back({c0 + 1, id(k + 1, ny), id(k, ny)}); // y max: normal +y
  }
  TriMesh m(std::move(v), std::move(tris));
  if (!(enclosed_volume(m) > 0.0))
    throw RunError("blade: the generated solid is wound inside out (a pstac bug)");
  return m;
}

} // namespace pstac::mesh
