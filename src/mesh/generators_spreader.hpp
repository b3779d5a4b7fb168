// Spreading blade: a rigid prism along y whose bottom edge is flat, rounded or chamfered.
#pragma once

#include "mesh/tri_mesh.hpp"

namespace pstac::mesh {

// The blade's cross-section in the xz plane (thickness along x, height along z) extruded along
// y over `length`, centred on `bottom_center` = the middle of its lowest line. It travels along
// +x, so +x is its leading face (the one that pushes the heap). Bottom edges:
//   flat:    a rectangle; the whole thickness at the gap;
//   round:   a half cylinder of diameter `thickness` (a rounded tip);
//   chamfer: the leading face is cut back at `chamfer_angle` from the horizontal, so only the
//            trailing edge sits at the gap and powder is pressed under the slope.
// Closed, outward normals; n_length cells along y (0: about square), n_round facets on the
// rounded tip. Throws InputError for sizes <= 0 or a chamfer that does not fit the height.
enum class BladeEdge { Flat, Round, Chamfer };
struct BladeSpec {
  Vec3 bottom_center;
  double thickness = 1e-3, height = 10e-3, length = 70e-3;
  BladeEdge edge = BladeEdge::Flat;
  double chamfer_angle = 0.7853981633974483; // 45°
  int n_length = 0, n_round = 12;
};
TriMesh make_blade(const BladeSpec& spec);

} // namespace pstac::mesh
