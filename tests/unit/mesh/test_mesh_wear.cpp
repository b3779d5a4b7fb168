// Archard wear of a mesh body: a sphere held pressed into a plate that slides under it wears the
// triangles it touches by k F_n s / H, F_n the contact's normal load and s the distance slid.
#include "mesh/archard_wear.hpp"
#include "test_mesh_body_support.hpp"

using namespace pstac;
using namespace body_test;

TEST_CASE("Archard's law: volume k F s / H, none without load", "[mesh][wear]") {
  const mesh::ArchardParams p{1e-3, 5e9};
  CHECK(mesh::archard_volume(p, 10.0, 0.02) == Approx(1e-3 * 10.0 * 0.02 / 5e9).epsilon(1e-15));
  CHECK(mesh::archard_volume(p, -1.0, 0.02) == 0.0); // a pull (cohesion) wears nothing
  CHECK(mesh::archard_volume(mesh::ArchardParams{}, 10.0, 0.02) == 0.0);
}

namespace {

// The sphere stays put, overlapping the plate by delta (explicit K_n, so F_n = K_n delta with no
// normal motion to damp); the plate slides along x at u for N steps: s = u N dt.
struct SlidingPlate {
  static constexpr double kn = 2e4, r = 0.5e-3, delta = 2e-6, u = 0.03, dt = 1e-6;
  static constexpr int steps = 4000;
  mesh::ArchardParams wear{2e-3, 3e9};
  std::unique_ptr<mesh::MeshBody> body;

  SlidingPlate() {
    Law law;
    law.kn = kn;
    law.mu = 0.4;
    body = std::make_unique<mesh::MeshBody>(
        "plate", plate(0.01, 6), 1,
        std::make_unique<mesh::ConstantMotion>(Vec3{u, 0, 0}, Vec3{0, 0, 1}, 0.0, Vec3{}),
        table(law), 0.1e-3, MPI_COMM_SELF);
    body->enable_wear(wear);
    dem::ParticleStore p;
    p.add(0, {0.0007, -0.0003, r - delta}, r, 2500.0, 0);
    const std::vector<std::int32_t> owned = {0};
    for (int k = 1; k <= steps; ++k) {
      body->advance(k * dt, dt);
      p.f[0] = p.t[0] = {};
      body->add_forces(p, owned, dt);
    }
  }
};

} // namespace

TEST_CASE("a sphere pressed on a sliding plate wears it by Archard's law", "[mesh][wear]") {
  ensure_mpi();
  const SlidingPlate run;
  const mesh::MeshBody& plate_body = *run.body;
  const mesh::ArchardParams& wear = run.wear;
  using S = SlidingPlate;
  const std::vector<double> v = plate_body.wear_volume(MPI_COMM_SELF);
  double total = 0.0;
  int worn = 0;
  for (double x : v) {
    total += x;
    worn += x > 0.0;
  }
  const double expected =
      wear.coefficient * S::kn * S::delta * S::u * S::steps * S::dt / wear.hardness;
  INFO("worn " << total << " m3 over " << worn << " triangles, expected " << expected);
  CHECK(worn >= 1);
  CHECK(total == Approx(expected).epsilon(1e-9));
  CHECK(v.size() == static_cast<std::size_t>(plate_body.mesh().num_triangles()));
}

TEST_CASE("worn vertices: the surface recedes by the worn volume, once", "[mesh][wear]") {
  ensure_mpi();
  // As above (a sphere pressed on a plate sliding under it), then the wear moved into the
  // plate's vertices. On a flat face each vertex moves straight in, by its triangles' worn
  // volume over their area, and the volume between the old and the new surface,
  // sum over triangles of area x the mean of its vertices' displacements, is the worn volume
  // exactly (each triangle's volume is shared out to its three vertices and back).
  SlidingPlate run;
  mesh::MeshBody& body = *run.body;
  const std::vector<Vec3> before = body.reference().vertices();
  const std::vector<double> worn = body.wear_volume(MPI_COMM_SELF);
  double total = 0.0;
  for (double v : worn) total += v;
  REQUIRE(total > 0.0);
  const double deepest = body.move_worn_vertices(MPI_COMM_SELF);
  const std::vector<Vec3>& after = body.reference().vertices();
  const Vec3 n = body.reference().face_normal(0); // the plate's normal, towards the sphere
  double swept = 0.0, most = 0.0;
  bool straight = true;
  for (std::size_t v = 0; v < after.size(); ++v) {
    const Vec3 d = before[v] - after[v];
    straight = straight && norm(d - n * dot(d, n)) <= 1e-15 && dot(d, n) >= 0.0;
    most = std::max(most, dot(d, n));
  }
  for (int t = 0; t < body.reference().num_triangles(); ++t) {
    const mesh::Tri& tri = body.reference().triangle(t);
    const double area =
        0.5 * norm(cross(before[tri[1]] - before[tri[0]], before[tri[2]] - before[tri[0]]));
    double mean = 0.0;
    for (int c = 0; c < 3; ++c) mean += dot(before[tri[c]] - after[tri[c]], n) / 3.0;
    swept += area * mean;
  }
  INFO("worn " << total << " m3, swept " << swept << " m3, deepest " << deepest << " m");
  CHECK(straight);
  CHECK(swept == Approx(total).epsilon(1e-9));
  CHECK(deepest == Approx(most).epsilon(1e-12));
  // The current pose follows the moved reference; a second call has nothing left to move.
  CHECK(body.mesh().num_vertices() == static_cast<int>(after.size()));
  CHECK(body.move_worn_vertices(MPI_COMM_SELF) == 0.0);
}
