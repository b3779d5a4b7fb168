// Motions: helical blade rates of thesis §6.4.2, closed-form poses, table interpolation and
// exact integration, force-controlled axial motion, velocity fields consistent with poses.
#include "core/error.hpp"
#include "mesh/motion_force.hpp"
#include "mesh/motion_table.hpp"
#include "mesh_test_support.hpp"
#include "test_mesh_body_support.hpp"

#include <numbers>

using namespace pstac;
using namespace pstac::mesh;
using namespace body_test;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Rotation about z by a, written out.
Vec3 rot_z(const Vec3& x, double a) {
  return {std::cos(a) * x.x - std::sin(a) * x.y, std::sin(a) * x.x + std::cos(a) * x.y, x.z};
}

// d/dt of a material point's world position, by central differences of the pose, must equal
// the motion's velocity field there (what the contacts use as surface velocity).
template <class SetTime>
void check_velocity_field(Motion& m, SetTime set_time, double t, const Vec3& x_ref, double tol) {
  const double h = 1e-6;
  set_time(t + h);
  const Vec3 plus = m.pose().apply(x_ref);
  set_time(t - h);
  const Vec3 minus = m.pose().apply(x_ref);
  set_time(t);
  const Vec3 fd = (plus - minus) / (2 * h);
  const Vec3 v = m.velocity().at(m.pose().apply(x_ref));
  mesh_test::check_vec(v, fd, tol);
}

} // namespace

TEST_CASE("helical blade: thesis 6.4.2 rates from tip speed, radius and helix angle",
          "[mesh][motion]") {
  // 23.5 mm blade, 100 mm/s tip speed, -5 deg helix: 8.48 rad/s and 8.72 mm/s downward.
  const HelicalRates r = helical_rates(0.1, 0.0235 / 2, -5 * kDeg);
  CHECK(r.omega == Approx(8.48).margin(0.005));
  CHECK(r.axial_speed == Approx(-8.72e-3).margin(0.005e-3));
  // The 48 mm glass-bead blade of §6.4.1 at the same tip speed: 4.15 rad/s, 8.72 mm/s.
  const HelicalRates g = helical_rates(0.1, 0.024, -5 * kDeg);
  CHECK(g.omega == Approx(4.15).margin(0.005));
  CHECK(g.axial_speed == Approx(-8.72e-3).margin(0.005e-3));
  // Exact values: the tip's speed along its helix is v_tip.
  CHECK(std::hypot(r.omega * 0.0235 / 2, r.axial_speed) == Approx(0.1).epsilon(1e-14));
  CHECK_THROWS_AS(helical_rates(0.1, 0.0, -5 * kDeg), InputError);
}

TEST_CASE("helical blade mesh: the pose after time t is the closed form", "[mesh][motion]") {
  ensure_mpi();
  const double R = 0.0235 / 2, tip = 0.1, alpha = -5 * kDeg;
  const Vec3 origin{0.001, -0.002, 0.03};
  // A flat blade (thin box) across the axis.
  TriMesh blade = make_box({-R + 0.001, -0.001, 0.0275}, {R + 0.001, -0.0005, 0.0325}, 2);
  auto motion =
      std::make_unique<ConstantMotion>(helical_motion(tip, R, alpha, Vec3{0, 0, 1}, origin));
  MeshBody b("blade", blade, 1, std::move(motion), table(Law{}), 1e-4, MPI_COMM_SELF);
  const double w = tip * std::cos(alpha) / R, vz = tip * std::sin(alpha);
  const double dt = 1.234e-5;
  double worst = 0.0;
  for (int n = 1; n <= 100000; ++n) {
    const double t = n * dt;
    b.advance(t, dt);
    if (n % 10000 != 0) continue;
    for (int v = 0; v < blade.num_vertices(); ++v) {
      const Vec3 want = rot_z(blade.vertex(v) - origin, w * t) + origin + Vec3{0, 0, vz * t};
      worst = std::max(worst, norm(b.mesh().vertex(v) - want));
    }
  }
  INFO("worst vertex error " << worst << " m after 1.234 s (" << w * 1.234 << " rad)");
  CHECK(worst <= 1e-15 * 100);
  // The axis origin went down 8.72 mm/s × t; the face normals turned with the blade.
  const double t = 100000 * dt;
  CHECK(b.torque_point().z == Approx(0.03 + vz * t).epsilon(1e-14));
  mesh_test::check_vec(b.mesh().face_normal(0), rot_z(blade.face_normal(0), w * t), 1e-12);
}

TEST_CASE("constant, roller and table motions: velocity field is the pose's derivative",
          "[mesh][motion]") {
  const Vec3 x_ref{0.01, -0.02, 0.005};
  {
    ConstantMotion m({0.01, 0.02, -0.03}, {1, 2, 3}, 5.0, {0.001, 0.002, 0.003});
    check_velocity_field(
        m, [&](double t) { m.set_time(t); }, 0.37, x_ref, 1e-8);
  }
  {
    ConstantMotion m = roller_motion(0.05, {1, 0, 0}, {0, 1, 0}, -40.0, {0, 0, 0.001});
    CHECK(m.kind() == "roller");
    check_velocity_field(
        m, [&](double t) { m.set_time(t); }, 0.1, x_ref, 1e-8);
    m.set_time(0.2);
    mesh_test::check_vec(m.pose().position, {0.01, 0, 0.001}, 1e-15);
  }
  {
    const std::vector<MotionTableRow> rows = {{0.0, {0, 0, 0}, 0.0},
                                              {0.5, {0.02, -0.01, 0}, 3.0},
                                              {1.0, {0.02, -0.01, 0.01}, 3.0},
                                              {2.0, {0, 0, 0}, -1.0}};
    TableMotion m(rows, {0, 0, 1}, {0.001, 0, 0});
    for (double t : {0.2, 0.7, 1.5, 2.5})
      check_velocity_field(
          m, [&](double s) { m.set_time(s); }, t, x_ref, 1e-8);
  }
  {
    ConstantMotion m = fixed_motion();
    CHECK_FALSE(m.moves());
    m.set_time(3.0);
    mesh_test::check_vec(m.pose().apply(x_ref), x_ref, 0.0);
  }
}

TEST_CASE("table motion: linear interpolation, exact integrals, held ends", "[mesh][motion]") {
  const PiecewiseLinear f({0.0, 1.0, 2.0, 3.0}, {0.0, 1.0, 1.0, 0.0});
  CHECK(f.value(0.5) == Approx(0.5).epsilon(1e-15));
  CHECK(f.value(-1.0) == 0.0);
  CHECK(f.value(4.0) == 0.0);
  CHECK(f.integral(1.0) == Approx(0.5).epsilon(1e-15));
  CHECK(f.integral(1.5) == Approx(1.0).epsilon(1e-15));
  CHECK(f.integral(2.5) == Approx(1.5 + 0.375).epsilon(1e-15));
  CHECK(f.integral(10.0) == Approx(2.0).epsilon(1e-15));
  // A table starting before 0 integrates from 0; before its first time the value is held.
  const PiecewiseLinear g({-1.0, 1.0}, {2.0, 4.0});
  CHECK(g.integral(1.0) == Approx(3.5).epsilon(1e-15));
  CHECK(g.integral(-2.0) == Approx(-(2.5 + 2.0)).epsilon(1e-15));

  // Spin up to 2 rad/s over 1 s, hold: angle at t = 2 is 1 + 2 = 3 rad, vertices follow.
  TableMotion m({{0.0, {0, 0, 0}, 0.0}, {1.0, {0.01, 0, 0}, 2.0}}, {0, 0, 1}, {});
  m.set_time(2.0);
  const Vec3 x{0.01, 0, 0};
  mesh_test::check_vec(m.pose().apply(x), rot_z(x, 3.0) + Vec3{0.015, 0, 0}, 1e-16);
}

TEST_CASE("table motion file: format and errors", "[mesh][motion]") {
  const auto dir = mesh_test::scratch_dir("motion_table");
  mesh_test::write_file(dir / "ok.csv", "# blade programme\ntime, vx, vy, vz, omega\n"
                                        "0, 0, 0, 0, 0\n0.5, 0, 0, -0.01, 8\n1, 0, 0, -0.01, 8\n");
  const auto rows = read_motion_table((dir / "ok.csv").string());
  REQUIRE(rows.size() == 3);
  CHECK(rows[1].velocity.z == -0.01);
  CHECK(rows[2].omega == 8.0);
  mesh_test::write_file(dir / "header.csv", "t, vx, vy, vz, w\n0, 0, 0, 0, 0\n");
  CHECK_THROWS_WITH(read_motion_table((dir / "header.csv").string()),
                    Catch::Contains("header line 'time, vx, vy, vz, omega'"));
  mesh_test::write_file(dir / "order.csv", "time, vx, vy, vz, omega\n0, 0, 0, 0, 0\n"
                                           "1, 0, 0, 0, 0\n1, 0, 0, 0, 0\n");
  CHECK_THROWS_WITH(read_motion_table((dir / "order.csv").string()),
                    Catch::Contains("order.csv:4: times must increase strictly"));
}

TEST_CASE("force-controlled motion without contacts accelerates at (F_app + M g) / M",
          "[mesh][motion]") {
  ensure_mpi();
  ForceMotionSpec spec;
  spec.axis = {0, 0, 1};
  spec.origin = {0, 0, 0.02};
  spec.applied_force = -1.5; // pushed down
  spec.mass = 0.2;
  spec.gravity = {0, 0, -9.81};
  spec.initial_speed = 0.01;
  spec.omega = 3.0; // a drill turning as it goes
  const double a = (spec.applied_force + spec.mass * -9.81) / spec.mass;
  TriMesh bit = make_box({-0.002, -0.002, 0.02}, {0.002, 0.002, 0.03}, 1);
  MeshBody b("drill", bit, 1, std::make_unique<ForceMotion>(spec), table(Law{}), 1e-4,
             MPI_COMM_SELF);
  const double dt = 1e-5;
  const int n = 20000;
  for (int k = 1; k <= n; ++k) b.advance(k * dt, dt);
  const double t = n * dt;
  const auto& fm = static_cast<const ForceMotion&>(b.motion());
  CHECK(fm.axial_speed() == Approx(0.01 + a * t).epsilon(1e-12));
  CHECK(fm.axial_travel() == Approx(0.01 * t + 0.5 * a * t * t).epsilon(1e-12));
  const Vec3 want = rot_z(bit.vertex(5) - spec.origin, 3.0 * t) + spec.origin +
                    Vec3{0, 0, 0.01 * t + 0.5 * a * t * t};
  // The travel is a sum over steps (it depends on the load), so rounding accumulates a little.
  mesh_test::check_vec(b.mesh().vertex(5), want, 1e-12);
  CHECK_THROWS_AS(ForceMotion(ForceMotionSpec{}), InputError); // no mass
}

TEST_CASE("force-controlled motion: a load equal to the applied force holds it still",
          "[mesh][motion]") {
  ForceMotionSpec spec;
  spec.applied_force = -2.0;
  spec.mass = 0.5;
  spec.gravity = {0, 0, -9.81};
  ForceMotion m(spec);
  // The particles push back with F_app + M g reversed (and a sideways part, which is guided).
  const Vec3 load{0.3, -0.1, 2.0 + 0.5 * 9.81};
  for (int k = 1; k <= 1000; ++k) m.advance(k * 1e-4, 1e-4, {load, {}, {}});
  CHECK(std::abs(m.axial_speed()) < 1e-12);
  CHECK(std::abs(m.axial_travel()) < 1e-15);
}

TEST_CASE("a force-controlled body in a film reaches the terminal speed F / c",
          "[mesh][motion][force]") {
  // With a dashpot c (the drill's lubricating film) and no contacts, M dv/dt = F - c v: the
  // speed approaches F / c as 1 - exp(-c t / M); the implicit step is stable at any c dt / M.
  for (const double c_dt_over_m : {1e-3, 10.0}) {
    ForceMotionSpec spec;
    spec.axis = {0, 0, 1};
    spec.applied_force = -2.0;
    spec.mass = 0.1;
    const double dt = 1e-4;
    spec.damping = c_dt_over_m * spec.mass / dt;
    ForceMotion m(spec);
    const double tau = spec.mass / spec.damping;
    const int steps = std::max(50, static_cast<int>(std::ceil(40.0 * tau / dt)));
    for (int k = 1; k <= steps; ++k) m.advance(k * dt, dt, Load{});
    INFO("c dt / M = " << c_dt_over_m);
    CHECK(m.axial_speed() == Approx(spec.applied_force / spec.damping).epsilon(1e-9));
  }
}

TEST_CASE("force-controlled motion with a moment of inertia: the drive torque spins it up",
          "[mesh][motion][force]") {
  // No load: I dw/dt = T, so w = w0 + T t / I and the angle w0 t + T t^2 / (2 I) (the
  // trapezoid is exact on a linear w).
  ensure_mpi();
  ForceMotionSpec spec;
  spec.axis = {0, 0, 1};
  spec.origin = {0.001, -0.002, 0.0};
  spec.mass = 0.1;
  spec.omega = 2.0;
  spec.inertia = 3e-4;
  spec.applied_torque = 6e-4; // 2 rad/s^2
  TriMesh bit = make_box({-0.002, -0.002, 0.0}, {0.004, 0.002, 0.01}, 1);
  MeshBody b("drill", bit, 1, std::make_unique<ForceMotion>(spec), table(Law{}), 1e-4,
             MPI_COMM_SELF);
  const double dt = 1e-4;
  const int n = 5000;
  for (int k = 1; k <= n; ++k) b.advance(k * dt, dt);
  const double t = n * dt;
  const auto& fm = static_cast<const ForceMotion&>(b.motion());
  CHECK(fm.spin() == Approx(2.0 + 2.0 * t).epsilon(1e-12));
  const Vec3 want = rot_z(bit.vertex(3) - spec.origin, 2.0 * t + t * t) + spec.origin;
  mesh_test::check_vec(b.mesh().vertex(3), want, 1e-11);
  CHECK(b.motion().velocity().omega.z == Approx(2.0 + 2.0 * t).epsilon(1e-12));
}

TEST_CASE("force-controlled spin: a load's torque is taken about the axis", "[mesh][motion]") {
  // A tangential force f at radius r, given with zero torque about its own point, turns the
  // body by r f about the axis; a drive torque of -r f holds it still. The axial load itself
  // balances the applied force and the weight, so nothing moves.
  ForceMotionSpec spec;
  spec.axis = {0, 0, 1};
  spec.origin = {0.5, 0.5, 0.0};
  spec.applied_force = -2.0;
  spec.mass = 0.5;
  spec.gravity = {0, 0, -9.81};
  spec.inertia = 1e-3;
  const double r = 0.03, f = 0.4;
  spec.applied_torque = -r * f;
  ForceMotion m(spec);
  const Load load{{0.0, f, 2.0 + 0.5 * 9.81}, {}, {0.5 + r, 0.5, 0.1}};
  for (int k = 1; k <= 1000; ++k) m.advance(k * 1e-4, 1e-4, load);
  CHECK(std::abs(m.spin()) < 1e-12);
  CHECK(std::abs(m.axial_speed()) < 1e-12);
  // Without the drive torque the load alone spins it up at r f / I.
  spec.applied_torque = 0.0;
  ForceMotion free_spin(spec);
  for (int k = 1; k <= 1000; ++k) free_spin.advance(k * 1e-4, 1e-4, load);
  CHECK(free_spin.spin() == Approx(r * f / 1e-3 * 0.1).epsilon(1e-12));
}

TEST_CASE("a mesh's external load moves its force-controlled motion, not its contact force",
          "[mesh][motion]") {
  ensure_mpi();
  ForceMotionSpec spec;
  spec.axis = {0, 0, 1};
  spec.applied_force = -1.0;
  spec.mass = 0.2;
  spec.gravity = {0, 0, -9.81};
  TriMesh plate = make_box({-0.01, -0.01, 0.0}, {0.01, 0.01, 0.002}, 1);
  MeshBody b("plate", plate, 1, std::make_unique<ForceMotion>(spec), table(Law{}), 1e-4,
             MPI_COMM_SELF);
  // A fluid holding it up: the applied force and the weight, reversed.
  b.set_external_load({0.0, 0.0, 1.0 + 0.2 * 9.81}, {});
  for (int k = 1; k <= 100; ++k) b.advance(k * 1e-4, 1e-4);
  const auto& fm = static_cast<const ForceMotion&>(b.motion());
  CHECK(std::abs(fm.axial_speed()) < 1e-12);
  CHECK(b.force().z == 0.0); // the particles' load alone
  b.set_external_load({}, {});
  b.advance(101e-4, 1e-4);
  CHECK(fm.axial_speed() == Approx(-(1.0 / 0.2 + 9.81) * 1e-4).epsilon(1e-12));
}
