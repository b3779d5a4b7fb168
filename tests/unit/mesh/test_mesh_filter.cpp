// The shared (host/device) contact filter of mesh_filter.hpp against the vector-based
// implementation it replaced (kept below verbatim as the reference): bitwise the same
// contacts, in the same order, for random spheres on a cube, a fine plate, a faceted
// cylinder, a random-diagonal plate and the FT4 blade and vessel; also through
// ContactArray, the fixed-capacity output the GPU kernel uses.
#include "mesh/generators.hpp"
#include "mesh/generators_ft4.hpp"
#include "mesh/mesh_contacts.hpp"
#include "mesh/mesh_filter.hpp"
#include "mesh/sphere_triangle.hpp"
#include "pstac_catch.hpp"

#include <algorithm>
#include <cstring>
#include <random>
#include <vector>

using namespace pstac;
using namespace pstac::mesh;

namespace {

// The implementation before the shared filter (git show 607d97f:src/mesh/mesh_contacts.cpp).
namespace ref {
struct Found {
  int tri;
  TriangleClosest cp;
};

TriangleClosest closest(const TriMesh& m, int t, const Vec3& x) {
  const Tri& c = m.triangle(t);
  return closest_point_on_triangle(m.vertex(c[0]), m.vertex(c[1]), m.vertex(c[2]), x);
}

MeshFeature feature_of(const TriMesh& m, int t, TriRegion r) {
  if (r == TriRegion::Face) return {FeatureKind::Face, t};
  if (is_edge(r)) return {FeatureKind::Edge, m.triangle_edges(t)[region_index(r)]};
  return {FeatureKind::Vertex, m.triangle(t)[region_index(r)]};
}

class Filter {
public:
  Filter(const TriMesh& m, const Vec3& x, std::vector<Found>& all)
      : m_(m), x_(x), all_(all), tol_(m.point_tolerance()) {}

  bool is_local_minimum(const Found& f, const MeshFeature& feat) {
    if (feat.kind == FeatureKind::Face) return true;
    if (feat.kind == FeatureKind::Edge) {
      const MeshEdge& e = m_.edge(feat.id);
      if (e.shape == EdgeShape::Concave && e.oriented) {
        const auto tris = m_.edge_triangles(feat.id);
        const Vec3 front = m_.face_normal(tris[0]) + m_.face_normal(tris[1]);
        if (dot(x_ - f.cp.point, front) > 0.0) return false;
      }
      return all_agree(m_.edge_triangles(feat.id), f);
    }
    return all_agree(m_.vertex_triangles(feat.id), f);
  }

private:
  bool all_agree(std::span<const int> incident, const Found& f) {
    const double tol2 = tol_ * tol_;
    for (int t : incident)
      if (t != f.tri && norm2(nearest_of(t).point - f.cp.point) > tol2) return false;
    return true;
  }

  // `all_` is sorted by triangle: candidates are looked up, others computed.
  TriangleClosest nearest_of(int t) {
    auto it = std::lower_bound(all_.begin(), all_.end(), t,
                               [](const Found& f, int tri) { return f.tri < tri; });
    if (it != all_.end() && it->tri == t) return it->cp;
    return closest(m_, t, x_);
  }

  const TriMesh& m_;
  Vec3 x_;
  std::vector<Found>& all_;
  double tol_;
};

void reference_contacts(const TriMesh& mesh, const Vec3& centre, double radius,
                        std::span<const int> candidates, std::vector<MeshContact>& out) {
  out.clear();
  std::vector<int> tris(candidates.begin(), candidates.end());
  std::sort(tris.begin(), tris.end());
  tris.erase(std::unique(tris.begin(), tris.end()), tris.end());

  std::vector<Found> all;
  all.reserve(tris.size());
  for (int t : tris) all.push_back({t, closest(mesh, t, centre)});

  Filter filter(mesh, centre, all);
  for (const Found& f : all) {
    if (!(f.cp.distance < radius)) continue;
    const MeshFeature feat = feature_of(mesh, f.tri, f.cp.region);
    if (!filter.is_local_minimum(f, feat)) continue;
    out.push_back({f.cp.normal, radius - f.cp.distance, f.cp.point, f.tri, feat});
  }

  std::stable_sort(out.begin(), out.end(), [](const MeshContact& a, const MeshContact& b) {
    return a.feature.kind < b.feature.kind; // faces first; triangle order kept within a kind
  });
  const double tol2 = mesh.point_tolerance() * mesh.point_tolerance();
  std::size_t kept = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    bool duplicate = false;
    for (std::size_t j = 0; j < kept && !duplicate; ++j)
      duplicate = feature_key(out[j].feature) == feature_key(out[i].feature) ||
                  norm2(out[j].point - out[i].point) <= tol2;
    if (!duplicate) out[kept++] = out[i];
  }
  out.resize(kept);
}

} // namespace ref

bool same_bits(const MeshContact& a, const MeshContact& b) {
  return std::memcmp(&a.normal, &b.normal, sizeof(Vec3)) == 0 &&
         std::memcmp(&a.point, &b.point, sizeof(Vec3)) == 0 &&
         std::memcmp(&a.overlap, &b.overlap, sizeof(double)) == 0 && a.triangle == b.triangle &&
         feature_key(a.feature) == feature_key(b.feature);
}

// Random spheres around the mesh's box; returns how many contacts were compared.
long compare_on(const TriMesh& m, double rmin, double rmax, int samples, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Vec3 lo = m.lo() - Vec3{rmax, rmax, rmax}, hi = m.hi() + Vec3{rmax, rmax, rmax};
  std::vector<int> all(m.num_triangles());
  for (int t = 0; t < m.num_triangles(); ++t) all[t] = t;
  long compared = 0;
  std::vector<MeshContact> a, b;
  for (int s = 0; s < samples; ++s) {
    Vec3 x{lo.x + (hi.x - lo.x) * u(rng), lo.y + (hi.y - lo.y) * u(rng),
           lo.z + (hi.z - lo.z) * u(rng)};
    // Every fourth sphere sits right above a vertex or edge midpoint: the filter's hard cases.
    if (s % 4 == 1) x = m.vertex(static_cast<int>(u(rng) * m.num_vertices()));
    if (s % 4 == 2) {
      const MeshEdge& e = m.edge(static_cast<int>(u(rng) * m.num_edges()));
      x = (m.vertex(e.v0) + m.vertex(e.v1)) * 0.5;
    }
    const double r = rmin + (rmax - rmin) * u(rng);
    if (s % 4 == 1 || s % 4 == 2) {
      const Vec3 dir{u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5};
      x += dir * (r * 1.2 / std::max(norm(dir), 1e-9) * u(rng));
    }
    // Candidates: every triangle within reach of the box test, shuffled, with repeats.
    std::vector<int> cand;
    for (int t = 0; t < m.num_triangles(); ++t) {
      const Tri& c = m.triangle(t);
      bool near = false;
      for (int k = 0; k < 3; ++k) near = near || norm(m.vertex(c[k]) - x) < r + 2.0 * rmax;
      if (near || u(rng) < 0.02) cand.push_back(t);
    }
    if (!cand.empty()) cand.push_back(cand[0]);
    std::shuffle(cand.begin(), cand.end(), rng);
    ref::reference_contacts(m, x, r, cand, a);
    sphere_mesh_contacts(m, x, r, cand, b);
    REQUIRE(a.size() == b.size());
    for (std::size_t k = 0; k < a.size(); ++k) REQUIRE(same_bits(a[k], b[k]));
    // The GPU's fixed-capacity output on the sorted candidates: the same again.
    std::sort(cand.begin(), cand.end());
    cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
    ContactArray<8> fixed;
    sphere_mesh_contacts_sorted(m.view(), x, r, cand.data(), static_cast<int>(cand.size()), fixed);
    REQUIRE(!fixed.overflow);
    REQUIRE(fixed.size() == static_cast<int>(a.size()));
    for (int k = 0; k < fixed.size(); ++k) REQUIRE(same_bits(a[k], fixed[k]));
    compared += static_cast<long>(a.size());
  }
  return compared;
}

} // namespace

TEST_CASE("shared mesh filter: bitwise the reference implementation", "[mesh][contacts]") {
  long n = 0;
  n += compare_on(make_box({0, 0, 0}, {1, 1, 1}, 3), 0.05, 0.6, 3000, 1);
  PlateSpec plate;
  plate.origin = {-1.0, -1.0, 0.0};
  plate.u = {2.0, 0.0, 0.0};
  plate.v = {0.0, 2.0, 0.0};
  plate.nx = plate.ny = 8;
  n += compare_on(make_plate(plate), 0.05, 0.4, 2000, 2);
  plate.random_diagonals = true;
  plate.seed = 5;
  n += compare_on(make_plate(plate), 0.05, 0.4, 2000, 3);
  CylinderSpec cyl;
  cyl.radius = 1.0;
  cyl.height = 1.0;
  cyl.n_theta = 24;
  cyl.n_z = 3;
  n += compare_on(make_cylinder_inside(cyl), 0.05, 0.5, 2000, 4);
  n += compare_on(make_ft4_impeller(ft4_impeller_48mm()), 0.5e-3, 2e-3, 1500, 5);
  n += compare_on(make_ft4_vessel(ft4_vessel_50mm()), 0.5e-3, 2e-3, 1500, 6);
  INFO("contacts compared: " << n);
  CHECK(n > 3000);
}
