// Valid contacts of one sphere with a triangle mesh: one per touched surface point.
#pragma once

#include "mesh/mesh_filter.hpp" // MeshFeature, MeshContact, the shared filter
#include "mesh/tri_mesh.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace pstac::mesh {

// Contacts of the sphere (centre, radius) with the candidate triangles (e.g. a neighbour
// list; duplicates allowed). The candidates must hold every triangle within `radius` of the
// centre: a missing one loses its contact. Triangles incident to a touched edge or vertex are
// looked up in the mesh when not candidates, so the filter does not depend on the list.
// Output order: faces, edges, vertices, each by triangle id.
void sphere_mesh_contacts(const TriMesh& mesh, const Vec3& centre, double radius,
                          std::span<const int> candidates, std::vector<MeshContact>& out);

std::vector<MeshContact> sphere_mesh_contacts(const TriMesh& mesh, const Vec3& centre,
                                              double radius, std::span<const int> candidates);

} // namespace pstac::mesh
