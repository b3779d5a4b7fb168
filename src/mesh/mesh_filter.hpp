// The valid contacts of one sphere with a triangle mesh, written once for the CPU (MeshBody,
// through sphere_mesh_contacts() in mesh_contacts.hpp) and the GPU (cuda/mesh_forces.cu): a
// flat view of the mesh (plain pointers into host or device arrays) and the filter on it,
// with no allocation, no std:: containers and a caller-provided, fixed-capacity output.
#pragma once

#include "core/vec3.hpp"
#include "mesh/mesh_edge.hpp" // MeshEdge, EdgeShape
#include "mesh/sphere_triangle.hpp"

#include <cstdint>

// Which per-triangle contacts are real (the filter of Hu et al. 2013, step 2-b of §7.3.1).
//
// Each triangle reports its nearest point to the centre. The surface touches the sphere at
// the local minima of the distance over the whole mesh; a triangle's nearest point is such a
// minimum unless a neighbour comes closer right next to it. So:
//  * a face point (inside a triangle) is always a local minimum: kept;
//  * a point on edge e or vertex v is kept only if every triangle incident to e (or v)
//    has that same point as its own nearest point. If one of them is nearer elsewhere (its
//    face, another of its edges), the distance falls moving into it, so the point is not a
//    minimum and the sphere's real contact is reported by that triangle instead. This is
//    Hu et al.'s "drop an edge/vertex contact when a neighbouring face covers it" made
//    exact for edges covered by other edges (a large sphere at a cube edge also reaches the
//    corner of the next triangle, which must not add a contact);
//  * an edge that is concave seen from the centre's side is never a minimum (both faces are
//    nearer), which convexity tells without looking at the neighbours;
//  * finally, contacts at the same point (within the mesh's point tolerance) are one
//    contact: the two triangles of a flat edge both see a centre right above it as Face,
//    and every triangle of a fan reports the shared vertex. The highest-dimensional feature
//    wins (face, then edge, then vertex), then the lowest triangle id, so a face contact keeps
//    the exact plane normal and the choice does not depend on the candidates' order.
// On a flat plate this leaves exactly one contact at every position, equal to the plane's.
// Known limit: where a faceted curved surface is concave (the inside of a tessellated
// cylinder), a sphere near a seam touches both facets and gets two face contacts, each about
// as deep as the one contact of the smooth surface (the faceted valley really is there).
// The deepest overlap converges to the smooth one as 1/n², the summed force does not.
//
// Streaming form (no list to sort): the candidates are visited once per feature kind (faces,
// then edges, then vertices; each in increasing triangle id), and each accepted contact is
// compared with those already kept. That is exactly "sort by kind (stable), then drop every
// contact at the point or feature of an earlier kept one", so only the kept contacts are
// stored. Incident triangles' nearest points are recomputed (the same pure function on the
// same inputs: the same bits on one machine), so nothing per candidate is stored either.

namespace pstac::mesh {

enum class FeatureKind : int { Face = 0, Edge = 1, Vertex = 2 };

// The mesh feature a contact lies on; id is a triangle, a global edge or a vertex id.
struct MeshFeature {
  FeatureKind kind = FeatureKind::Face;
  int id = 0;
};

// One integer per feature, for keying tangential history per particle-feature pair.
PSTAC_HD std::uint64_t feature_key(const MeshFeature& f) {
  return (static_cast<std::uint64_t>(f.kind) << 32) | static_cast<std::uint32_t>(f.id);
}

struct MeshContact {
  Vec3 normal;         // unit, from the surface towards the sphere centre
  double overlap;      // radius - distance, > 0
  Vec3 point;          // the surface point nearest to the centre
  int triangle;        // the triangle that produced it (one of those holding `point`)
  MeshFeature feature; // face of `triangle`, or the edge / vertex the point lies on
};

// A triangle mesh as flat arrays (TriMesh::view() on the host; DeviceDem's copies on the GPU).
struct MeshView {
  int n_vertices = 0, n_triangles = 0, n_edges = 0;
  const Vec3* vertices = nullptr;
  const int* triangles = nullptr;      // 3 corners per triangle
  const Vec3* normals = nullptr;       // unit face normal per triangle
  const int* triangle_edges = nullptr; // 3 global edge ids per triangle (edge k: corners k, k+1)
  const MeshEdge* edges = nullptr;     // shape and orientation flags per edge
  const int* edge_offsets = nullptr;   // CSR (n_edges + 1): triangles of each edge, ascending
  const int* edge_triangles = nullptr;
  const int* vertex_offsets = nullptr; // CSR (n_vertices + 1): each vertex's fan, ascending
  const int* vertex_triangles = nullptr;
  double point_tolerance = 0.0; // points closer than this are one point
};

PSTAC_HD TriangleClosest closest_on(const MeshView& m, int t, const Vec3& x) {
  const int* c = m.triangles + 3 * t;
  return closest_point_on_triangle(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]], x);
}

PSTAC_HD MeshFeature feature_of(const MeshView& m, int t, TriRegion r) {
  if (r == TriRegion::Face) return {FeatureKind::Face, t};
  if (is_edge(r)) return {FeatureKind::Edge, m.triangle_edges[3 * t + region_index(r)]};
  return {FeatureKind::Vertex, m.triangles[3 * t + region_index(r)]};
}

// Whether every triangle of incident[0, n) other than `tri` has `point` as its nearest point.
PSTAC_HD bool incident_agree(const MeshView& m, const int* incident, int n, int tri,
                             const Vec3& point, const Vec3& x) {
  const double tol2 = m.point_tolerance * m.point_tolerance;
  for (int k = 0; k < n; ++k) {
    const int t = incident[k];
    if (t != tri && norm2(closest_on(m, t, x).point - point) > tol2) return false;
  }
  return true;
}

// Whether triangle `tri`'s nearest point cp (on feature `feat`) is a local minimum of the
// distance from x over the whole mesh (see the comment at the top).
PSTAC_HD bool is_local_minimum(const MeshView& m, const Vec3& x, int tri, const TriangleClosest& cp,
                               const MeshFeature& feat) {
  if (feat.kind == FeatureKind::Face) return true;
  if (feat.kind == FeatureKind::Edge) {
    const MeshEdge& e = m.edges[feat.id];
    const int* tris = m.edge_triangles + m.edge_offsets[feat.id];
    const int n = m.edge_offsets[feat.id + 1] - m.edge_offsets[feat.id];
    if (e.shape == EdgeShape::Concave && e.oriented) {
      const Vec3 front = m.normals[tris[0]] + m.normals[tris[1]];
      if (dot(x - cp.point, front) > 0.0) return false;
    }
    return incident_agree(m, tris, n, tri, cp.point, x);
  }
  const int* fan = m.vertex_triangles + m.vertex_offsets[feat.id];
  const int n = m.vertex_offsets[feat.id + 1] - m.vertex_offsets[feat.id];
  return incident_agree(m, fan, n, tri, cp.point, x);
}

// Candidate triangle t's nearest point to x when it lies within `radius`, and the feature it
// lies on (not yet checked for being a local minimum). A triangle is no nearer than its
// plane: most candidates under a particle (a fine substrate) are rejected by one dot product
// before the closest-point search.
PSTAC_HD bool triangle_in_reach(const MeshView& m, const Vec3& x, double radius, int t,
                                TriangleClosest& cp, MeshFeature& feat) {
  if (!(fabs(dot(x - m.vertices[m.triangles[3 * t]], m.normals[t])) < radius)) return false;
  cp = closest_on(m, t, x);
  if (!(cp.distance < radius)) return false;
  feat = feature_of(m, t, cp.region);
  return true;
}

// Appends c to out unless a kept contact has its feature or a point within sqrt(tol2) of it.
template <class Out>
PSTAC_HD void keep_unless_duplicate(Out& out, const MeshContact& c, double tol2) {
  for (int j = 0; j < out.size(); ++j)
    if (feature_key(out[j].feature) == feature_key(c.feature) ||
        norm2(out[j].point - c.point) <= tol2)
      return;
  out.push(c);
}

// Contacts of the sphere (centre, radius) with the candidate triangles cand[0, n), which must
// be sorted ascending without repeats and hold every triangle within `radius` of the centre
// (triangles incident to a touched edge or vertex are looked up in the mesh, so the result
// does not depend on which other triangles are candidates). Kept contacts go to `out`, in the
// order faces, edges, vertices, each by triangle id. Out provides
//   int size() const;  const MeshContact& operator[](int) const;  void push(const MeshContact&);
// (a fixed-capacity Out on the GPU records an overflow in push()). The GPU runs the same
// passes with a warp's lanes over the candidates (mesh_forces.cu).
template <class Out>
PSTAC_HD void sphere_mesh_contacts_sorted(const MeshView& m, const Vec3& x, double radius,
                                          const int* cand, int n, Out& out) {
  const double tol2 = m.point_tolerance * m.point_tolerance;
  bool wanted[3] = {true, false, false}; // edge and vertex passes only when one is in reach
  for (int kind = 0; kind < 3; ++kind) {
    if (!wanted[kind]) continue;
    for (int k = 0; k < n; ++k) {
      const int t = cand[k];
      TriangleClosest cp;
      MeshFeature feat;
      if (!triangle_in_reach(m, x, radius, t, cp, feat)) continue;
      const int fk = static_cast<int>(feat.kind);
      if (fk != kind) {
        wanted[fk] = true;
        continue;
      }
      if (!is_local_minimum(m, x, t, cp, feat)) continue;
      keep_unless_duplicate(out, MeshContact{cp.normal, radius - cp.distance, cp.point, t, feat},
                            tol2);
    }
  }
}

// A fixed-capacity Out for sphere_mesh_contacts_sorted() (GPU kernels, tests).
template <int Capacity> struct ContactArray {
  MeshContact c[Capacity];
  int n = 0;
  bool overflow = false;
  PSTAC_HD int size() const { return n; }
  PSTAC_HD const MeshContact& operator[](int k) const { return c[k]; }
  PSTAC_HD void push(const MeshContact& x) {
    if (n < Capacity)
      c[n++] = x;
    else
      overflow = true;
  }
};

} // namespace pstac::mesh
