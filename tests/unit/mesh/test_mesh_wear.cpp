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

TEST_CASE("a sphere pressed on a sliding plate wears it by Archard's law", "[mesh][wear]") {
  ensure_mpi();
  // The sphere stays put, overlapping the plate by delta (explicit K_n, so F_n = K_n delta with
  // no normal motion to damp); the plate slides along x at u for N steps: s = u N dt.
  Law law;
  law.kn = 2e4;
  law.mu = 0.4;
  const double r = 0.5e-3, delta = 2e-6, u = 0.03, dt = 1e-6;
  const int steps = 4000;
  const dem::MaterialTable mats = table(law);
  mesh::MeshBody plate_body(
      "plate", plate(0.01, 6), 1,
      std::make_unique<mesh::ConstantMotion>(Vec3{u, 0, 0}, Vec3{0, 0, 1}, 0.0, Vec3{}), mats,
      0.1e-3, MPI_COMM_SELF);
  const mesh::ArchardParams wear{2e-3, 3e9};
  plate_body.enable_wear(wear);
  dem::ParticleStore p;
  p.add(0, {0.0007, -0.0003, r - delta}, r, 2500.0, 0);
  const std::vector<std::int32_t> owned = {0};
  for (int k = 1; k <= steps; ++k) {
    plate_body.advance(k * dt, dt);
    p.f[0] = p.t[0] = {};
    plate_body.add_forces(p, owned, dt);
  }
  const std::vector<double> v = plate_body.wear_volume(MPI_COMM_SELF);
  double total = 0.0;
  int worn = 0;
  for (double x : v) {
    total += x;
    worn += x > 0.0;
  }
  const double expected = wear.coefficient * law.kn * delta * u * steps * dt / wear.hardness;
  INFO("worn " << total << " m3 over " << worn << " triangles, expected " << expected);
  CHECK(worn >= 1);
  CHECK(total == Approx(expected).epsilon(1e-9));
  CHECK(v.size() == static_cast<std::size_t>(plate_body.mesh().num_triangles()));
}
