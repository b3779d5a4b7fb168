#include "mesh/mesh_contacts.hpp"

#include <algorithm>

// The filter itself (which per-triangle contacts are real, and why) is in mesh_filter.hpp,
// shared with the GPU kernels; this is the host entry point on a TriMesh.

namespace pstac::mesh {

namespace {

// The Out of sphere_mesh_contacts_sorted() on a std::vector (no capacity limit on the CPU).
struct VectorOut {
  std::vector<MeshContact>& v;
  int size() const { return static_cast<int>(v.size()); }
  const MeshContact& operator[](int k) const { return v[k]; }
  void push(const MeshContact& c) { v.push_back(c); }
};

} // namespace

void sphere_mesh_contacts(const TriMesh& mesh, const Vec3& centre, double radius,
                          std::span<const int> candidates, std::vector<MeshContact>& out) {
  out.clear();
  std::vector<int> tris(candidates.begin(), candidates.end());
  std::sort(tris.begin(), tris.end());
  tris.erase(std::unique(tris.begin(), tris.end()), tris.end());
  VectorOut sink{out};
  sphere_mesh_contacts_sorted(mesh.view(), centre, radius, tris.data(),
                              static_cast<int>(tris.size()), sink);
}

std::vector<MeshContact> sphere_mesh_contacts(const TriMesh& mesh, const Vec3& centre,
                                              double radius, std::span<const int> candidates) {
  std::vector<MeshContact> out;
  sphere_mesh_contacts(mesh, centre, radius, candidates, out);
  return out;
}

} // namespace pstac::mesh
