#include "mesh/generators_bit.hpp"

#include "core/error.hpp"
#include "mesh/generators.hpp"
#include "mesh/generators_solids.hpp"
#include "mesh/transform.hpp"
#include "mesh/vertex_merge.hpp"

#include <array>
#include <cmath>
#include <fmt/format.h>
#include <vector>

namespace pstac::mesh {

TriMesh make_drag_bit(const DragBitSpec& s) {
  if (!(s.diameter > 0.0 && s.length > 0.0 && s.blade_width > 0.0 && s.blade_height > 0.0))
    throw InputError("drag bit: diameter, length, blade width and height must be > 0");
  if (s.blades < 1) throw InputError("drag bit: needs at least one blade");
  const double r = 0.5 * s.diameter;
  std::vector<std::array<Vec3, 3>> soup;
  auto add = [&soup](const TriMesh& m, const Mat3& turn, const Vec3& shift) {
    for (const Tri& t : m.triangles())
      soup.push_back({turn * m.vertex(t[0]) + shift, turn * m.vertex(t[1]) + shift,
                      turn * m.vertex(t[2]) + shift});
  };
  RollerSpec body;
  body.center = {0.0, 0.0, 0.5 * s.length};
  body.axis = {0.0, 0.0, 1.0};
  body.diameter = s.diameter;
  body.length = s.length;
  body.n_theta = s.n_theta;
  add(make_roller(body), Mat3{}, s.face_center);
  // A blade along +x from near the axis to the rim (its outer end a hair inside the body's
  // facets, which lie inside the circle), reaching a tenth of its height into the body. The
  // blades start where neighbours no longer overlap, so no two faces lie on top of each other.
  const double reach = r * std::cos(M_PI / s.n_theta) - 1e-9 * r;
  const double start = s.blades > 1 ? 0.51 * s.blade_width / std::tan(M_PI / s.blades) : 0.0;
  if (s.blades > 1 && start >= reach)
    throw InputError(fmt::format("drag bit: {} blades of {:.4g} mm leave no room on a face of "
                                 "{:.4g} mm",
                                 s.blades, s.blade_width * 1e3, s.diameter * 1e3));
  const Vec3 lo{start, -0.5 * s.blade_width, -s.blade_height};
  const Vec3 hi{reach, 0.5 * s.blade_width, 0.1 * s.blade_height};
  const TriMesh blade = make_box(lo, hi);
  for (int k = 0; k < s.blades; ++k)
    add(blade, rotation_from_axis_angle({0.0, 0.0, 1.0}, 2.0 * M_PI * k / s.blades), s.face_center);
  IndexedTriangles m = merge_vertices(soup, TriMesh::kRelPointTol);
  return TriMesh(std::move(m.vertices), std::move(m.triangles));
}

} // namespace pstac::mesh
