// Plain types of a triangle mesh's edges and the face normal, shared with device code (no
// C++20 library types: the CUDA sources are compiled as C++17).
#pragma once

#include "core/vec3.hpp"

namespace pstac::mesh {

// Open: one triangle (a boundary); NonManifold: more than two. For two triangles, the
// dihedral tells Flat / Convex (a ridge seen from the first triangle's front side, the side
// its normal points to) / Concave (a valley seen from that side).
enum class EdgeShape : int { Open = 0, Flat = 1, Convex = 2, Concave = 3, NonManifold = 4 };

struct MeshEdge {
  int v0 = 0, v1 = 0; // vertex ids, v0 < v1
  EdgeShape shape = EdgeShape::Open;
  // Angle between the two face normals (rad), > 0 convex, < 0 concave, 0 flat or not two
  // triangles.
  double dihedral = 0.0;
  // The two triangles run along the edge in opposite directions (consistent winding), so
  // their normals point to the same side and convexity means the same from both.
  bool oriented = false;
};

// Unit normal (b - a) × (c - a) / |...| of a triangle (host and device).
PSTAC_HD Vec3 unit_face_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = cross(b - a, c - a);
  return n / norm(n);
}

} // namespace pstac::mesh
