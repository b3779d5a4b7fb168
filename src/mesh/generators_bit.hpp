// A parametric drag bit: a cylindrical body whose flat face carries radial blades (cutters).
#pragma once

#include "mesh/tri_mesh.hpp"

namespace pstac::mesh {

// The body is a closed cylinder of `diameter` and `length` along +z above its face at
// face_center.z; `blades` radial blades of `blade_width` (tangential) and `blade_height` (below
// the face) run from the axis to the rim at angles 2 pi k / blades from +x, so the bit's lowest
// points (the blades' edges) lie blade_height below the face. Each blade reaches a little into
// the body, so no face of the two touches another. Throws InputError for sizes <= 0, fewer than
// one blade or blades wider than the face allows.
struct DragBitSpec {
  Vec3 face_center;
  double diameter = 10e-3;
  double length = 10e-3;
  int blades = 3;
  double blade_width = 1e-3;
  double blade_height = 1e-3;
  int n_theta = 48;
};
TriMesh make_drag_bit(const DragBitSpec& spec);

} // namespace pstac::mesh
