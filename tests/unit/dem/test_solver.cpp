// Solver: restitution, static overlap, rotation switch, pouring, lost particles, periodicity.
#include "dem/contact_rows.hpp"
#include "dem/gather.hpp"
#include "dem/solver.hpp"
#include "dem/timestep.hpp"
#include "ensure_mpi.hpp"
#include "pstac_catch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <vector>

using namespace pstac;
using namespace pstac::dem;

namespace {

constexpr double kPi = std::numbers::pi;

// Eq. 6.2, written out here rather than taken from the library.
double damping_ratio(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return -l / std::sqrt(kPi * kPi + l * l);
}

struct Law {
  double e = 0.6;
  double mu = 0.3;
  double v_max = 0.02;
  double delta_max_ratio = 0.005;
  double kn = 0.0;
  TangentialLaw tangential = TangentialLaw::Slider;
};

// Material 0 "glass" (particles) and 1 "steel" (walls), every pair with the same linear law.
MaterialTable table(const Law& law) {
  MaterialTable t;
  t.materials.push_back({"glass", 2500.0, 0.0, 0.3});
  t.materials.push_back({"steel", 7800.0, 0.0, 0.3});
  PairParams p;
  p.normal = NormalLaw::Linear;
  p.tangential = law.tangential;
  p.restitution = law.e;
  p.damping_ratio = damping_ratio(law.e);
  p.friction = law.mu;
  p.v_max = law.v_max;
  p.delta_max_ratio = law.delta_max_ratio;
  p.kn_fixed = law.kn;
  p.defined = true;
  t.pairs.assign(4, p);
  return t;
}

Domain box(const Vec3& lo, const Vec3& hi) {
  Domain d;
  d.lo = lo;
  d.hi = hi;
  return d;
}

Wall floor_at(double z, int material = 1) {
  Wall w;
  w.type = WallType::Plane;
  w.point = {0, 0, z};
  w.axis = {0, 0, 1};
  w.material = material;
  return w;
}

double sphere_mass(double r) {
  return 2500.0 * 4.0 / 3.0 * kPi * r * r * r;
}

// Kn of eq. 6.1: m_eq (V_max / (ratio * phi))^2.
double kn_eq61(const Law& law, double m_eq, double phi) {
  return law.kn > 0.0 ? law.kn : m_eq * std::pow(law.v_max / (law.delta_max_ratio * phi), 2);
}

// Collision time of the linear law, written out: pi / (omega0 sqrt(1 - zeta^2)).
double t_collision(const Law& law, double m_eq, double phi) {
  const double z = damping_ratio(law.e);
  return kPi / std::sqrt(kn_eq61(law, m_eq, phi) / m_eq * (1.0 - z * z));
}

// A 20 x 20 x 40 mm box with a floor (dt 2e-5 s) and a pour of 0.8 mm spheres at 5000/s from
// a box near its top (count, start, interval and velocity set by each test).
Solver pour_box() {
  SolverSettings s;
  s.dt = 2e-5;
  s.skin = 0.1e-3;
  return Solver(MPI_COMM_SELF, box({-0.01, -0.01, 0}, {0.01, 0.01, 0.04}), table(Law{}),
                {floor_at(0.0)}, s);
}

InsertSpec pour_spec() {
  InsertSpec spec;
  spec.mode = InsertSpec::Mode::Pour;
  spec.region = Region::box({-0.005, -0.005, 0.03}, {0.005, 0.005, 0.035});
  spec.sizes = SizeDistribution::mono(0.8e-3);
  spec.density = 2500.0;
  spec.rate = 5000.0;
  return spec;
}

} // namespace

TEST_CASE("collision_time follows the linear law", "[dem][solver]") {
  const Law law;
  const MaterialTable t = table(law);
  const double r1 = 0.5e-3, r2 = 0.3e-3;
  const double m1 = sphere_mass(r1), m2 = sphere_mass(r2);
  const double meq = m1 * m2 / (m1 + m2);
  CHECK(collision_time(t.pair(0, 0), r1, m1, r2, m2) ==
        Approx(t_collision(law, meq, r1 + r2)).epsilon(1e-12));
  CHECK(collision_time(t.pair(0, 1), r1, m1, 0.0, 0.0) ==
        Approx(t_collision(law, m1, 2 * r1)).epsilon(1e-12));
}

TEST_CASE("sphere bouncing on a plane rebounds with the input restitution", "[dem][solver]") {
  ensure_mpi();
  for (double e : {0.3, 0.6, 0.9, 1.0}) {
    INFO("restitution " << e);
    Law law;
    law.e = e;
    const double r = 0.5e-3, m = sphere_mass(r);
    const double tc = t_collision(law, m, 2 * r);
    SolverSettings s;
    s.gravity = {0, 0, 0};
    s.dt = tc / 2000.0;
    s.skin = 0.1e-3;
    Solver solver(MPI_COMM_SELF, box({-0.01, -0.01, 0}, {0.01, 0.01, 0.02}), table(law),
                  {floor_at(0.0)}, s);
    const double v_in = 0.05;
    solver.particles.add(0, {0, 0, r + 0.05e-3}, r, 2500.0, 0);
    solver.particles.v[0] = {0, 0, -v_in};
    bool touched = false;
    double max_overlap = 0.0;
    long contact_steps = 0;
    for (int k = 0; k < 20000; ++k) {
      solver.step();
      const double overlap = r - solver.particles.x[0].z;
      if (overlap > 0.0) {
        touched = true;
        ++contact_steps;
        max_overlap = std::max(max_overlap, overlap);
      } else if (touched) {
        break;
      }
    }
    REQUIRE(touched);
    const Vec3 v = solver.particles.v[0];
    CHECK(v.z / v_in == Approx(e).margin(1e-3));
    CHECK(std::abs(v.x) + std::abs(v.y) == 0.0);
    CHECK(norm(solver.particles.w[0]) == 0.0);
    // Contact lasts the collision time; the undamped peak overlap is v_in / omega0.
    CHECK(contact_steps * s.dt == Approx(tc).epsilon(2e-3));
    if (e == 1.0) CHECK(max_overlap == Approx(v_in * tc / kPi).epsilon(1e-3));
  }
}

TEST_CASE("two spheres collide head-on with the input restitution", "[dem][solver]") {
  ensure_mpi();
  Law law;
  law.e = 0.7;
  const double r1 = 0.5e-3, r2 = 0.35e-3;
  const double m1 = sphere_mass(r1), m2 = sphere_mass(r2), meq = m1 * m2 / (m1 + m2);
  SolverSettings s;
  s.gravity = {0, 0, 0};
  s.dt = t_collision(law, meq, r1 + r2) / 2000.0;
  Solver solver(MPI_COMM_SELF, box({-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01}), table(law), {}, s);
  solver.particles.add(0, {-r1 - 0.01e-3, 0, 0}, r1, 2500.0, 0);
  solver.particles.add(1, {r2 + 0.01e-3, 0, 0}, r2, 2500.0, 0);
  solver.particles.v[0] = {0.04, 0, 0};
  solver.particles.v[1] = {-0.02, 0, 0};
  const double p0 = m1 * 0.04 - m2 * 0.02;
  for (int k = 0; k < 6000; ++k) solver.step();
  const auto& P = solver.particles;
  REQUIRE(norm(P.x[1] - P.x[0]) > r1 + r2); // separated again
  CHECK((P.v[1].x - P.v[0].x) / 0.06 == Approx(0.7).margin(1e-3));
  CHECK(m1 * P.v[0].x + m2 * P.v[1].x == Approx(p0).epsilon(1e-12));
}

TEST_CASE("sphere resting on a plane settles to overlap m g / Kn", "[dem][solver]") {
  ensure_mpi();
  for (const double kn : {0.0, 50.0}) {
    INFO("kn " << kn);
    Law law;
    law.e = 0.5;
    law.kn = kn;
    const double r = 0.4e-3, m = sphere_mass(r), g = 9.81;
    SolverSettings s;
    s.gravity = {0, 0, -g};
    s.dt = t_collision(law, m, 2 * r) / 50.0;
    s.skin = 0.1e-3;
    Solver solver(MPI_COMM_SELF, box({-0.01, -0.01, 0}, {0.01, 0.01, 0.02}), table(law),
                  {floor_at(0.001)}, s);
    solver.particles.add(0, {0.002, 0.003, 0.001 + r}, r, 2500.0, 0);
    const double tc = t_collision(law, m, 2 * r);
    const int steps = static_cast<int>(200 * tc / s.dt);
    for (int k = 0; k < steps; ++k) solver.step();
    const double overlap = 0.001 + r - solver.particles.x[0].z;
    const double want = m * g / kn_eq61(law, m, 2 * r); // m_eq = m against a wall
    CHECK(overlap == Approx(want).epsilon(1e-6));
    CHECK(std::abs(solver.particles.v[0].z) < 1e-9 * g * tc);
    const auto wf = solver.wall_forces();
    CHECK(wf[0].z == Approx(-m * g).epsilon(1e-6));
  }
}

TEST_CASE("stacked spheres: pair stiffness uses the reduced mass", "[dem][solver]") {
  ensure_mpi();
  Law law;
  law.e = 0.4;
  const double r = 0.5e-3, m = sphere_mass(r), g = 9.81;
  SolverSettings s;
  s.gravity = {0, 0, -g};
  s.dt = t_collision(law, 0.5 * m, 2 * r) / 50.0;
  s.rotation = true;
  Solver solver(MPI_COMM_SELF, box({-0.01, -0.01, 0}, {0.01, 0.01, 0.02}), table(law),
                {floor_at(0.0)}, s);
  solver.particles.add(0, {0, 0, r}, r, 2500.0, 0);
  solver.particles.add(1, {0, 0, 3 * r}, r, 2500.0, 0);
  for (int k = 0; k < 20000; ++k) solver.step();
  const auto& P = solver.particles;
  // The floor carries both spheres (m_eq = m); the pair carries the top one (m_eq = m / 2).
  CHECK(r - P.x[0].z == Approx(2 * m * g / kn_eq61(law, m, 2 * r)).epsilon(1e-6));
  CHECK(2 * r - (P.x[1].z - P.x[0].z) ==
        Approx(m * g / kn_eq61(law, 0.5 * m, 2 * r)).epsilon(1e-6));
}

TEST_CASE("rotation off keeps omega zero under a tangential force", "[dem][solver]") {
  ensure_mpi();
  for (bool rotation : {false, true}) {
    INFO("rotation " << rotation);
    Law law;
    law.mu = 0.3;
    const double r = 0.5e-3, m = sphere_mass(r), g = 9.81;
    const double kn = kn_eq61(law, m, 2 * r);
    const double d0 = m * g / kn; // resting overlap: the normal force is m g from the start
    SolverSettings s;
    s.gravity = {0, 0, -g};
    s.dt = t_collision(law, m, 2 * r) / 100.0;
    s.rotation = rotation;
    s.skin = 0.2e-3;
    Solver solver(MPI_COMM_SELF, box({-0.01, -0.01, 0}, {0.01, 0.01, 0.02}), table(law),
                  {floor_at(0.0)}, s);
    solver.particles.add(0, {0, 0, r - d0}, r, 2500.0, 0);
    const double v0 = 0.01;
    solver.particles.v[0] = {v0, 0, 0};
    // 100 steps (0.8 ms) end before the sliding stops (rolling would set in after 1 ms).
    const int steps = 100;
    for (int k = 0; k < steps; ++k) solver.step();
    const double T = steps * s.dt;
    const auto& P = solver.particles;
    CHECK(P.x[0].z == Approx(r - d0).epsilon(1e-9));
    if (!rotation) {
      CHECK(P.w[0].x == 0.0);
      CHECK(P.w[0].y == 0.0);
      CHECK(P.w[0].z == 0.0);
      // Sliding the whole time: v = v0 - mu g T.
      CHECK(P.v[0].x == Approx(v0 - law.mu * g * T).epsilon(1e-6));
    } else {
      // The friction torque spins the sphere up about +y at mu m g a / I.
      const double a = r - 0.5 * d0;
      CHECK(P.w[0].y == Approx(law.mu * m * g * a * T / P.inertia[0]).epsilon(1e-6));
      CHECK(P.v[0].x == Approx(v0 - law.mu * g * T).epsilon(1e-6));
    }
  }
}

TEST_CASE("pouring adds particles at the rate", "[dem][solver]") {
  ensure_mpi();
  Solver solver = pour_box();
  InsertSpec spec = pour_spec();
  spec.count = 40;
  spec.start = 1e-3;
  spec.velocity = {0, 0, -0.3};
  spec.interval = 1e-3; // batches of 5
  solver.add_inserter(spec);
  solver.insert_due();
  CHECK(solver.particles.size() == 0u);
  CHECK(solver.inserting());
  auto due = [](double t) {
    return t + 1e-15 < 1e-3
               ? 0L
               : std::min<long>(40, static_cast<long>(std::floor((t - 1e-3) * 5000.0 + 1.0)));
  };
  for (int k = 0; k < 600; ++k) {
    solver.step();
    INFO("t = " << solver.time);
    const long n = static_cast<long>(solver.particles.size());
    REQUIRE(n <= due(solver.time));
    REQUIRE(n >= due(solver.time - 1e-3 - 1e-12));
  }
  CHECK(solver.particles.size() == 40u);
  CHECK_FALSE(solver.inserting());
  // Unique global ids 0..39.
  std::vector<int> seen(40, 0);
  for (auto id : solver.particles.gid) ++seen.at(static_cast<std::size_t>(id));
  for (int c : seen) CHECK(c == 1);
}

// The GPU stepper runs steps_before_insertion() steps on the device and the next one on the
// host: it must name exactly the steps at which step() inserts.
TEST_CASE("steps_before_insertion names the steps that insert", "[dem][solver]") {
  ensure_mpi();
  Solver solver = pour_box();
  InsertSpec spec = pour_spec();
  spec.count = 20;
  spec.start = 0.3e-3;
  spec.interval = 1e-3; // a batch every 50 steps from step 15
  solver.add_inserter(spec);
  solver.insert_due();
  int batches = 0;
  while (solver.inserting()) {
    const long k = solver.steps_before_insertion(200);
    REQUIRE(k < 200);
    const std::size_t before = solver.particles.size();
    for (long j = 0; j < k; ++j) solver.step();
    CHECK(solver.particles.size() == before); // nothing inserted before the named step
    solver.step();
    CHECK(solver.particles.size() > before); // the named step inserts
    ++batches;
  }
  CHECK(batches >= 4); // 20 particles at up to 5 per batch
  CHECK(solver.particles.size() == 20u);
  CHECK(solver.steps_before_insertion(200) == 200);
}

TEST_CASE("particles leaving a non-periodic side are removed and counted", "[dem][solver]") {
  ensure_mpi();
  Law law;
  SolverSettings s;
  s.dt = 1e-5;
  s.gravity = {0, 0, 0};
  s.skin = 0.2e-3;
  Domain d = box({0, 0, 0}, {0.01, 0.01, 0.01});
  d.periodic[1] = true;
  Solver solver(MPI_COMM_SELF, d, table(law), {}, s);
  auto& P = solver.particles;
  // Three leave (through -x, +x and +z), two cross the periodic y sides, two stay.
  const Vec3 v[] = {{-1, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, -1, 0}, {0, 0, 0}, {0, 0, 0}};
  for (int k = 0; k < 7; ++k) {
    P.add(k, {0.002 + 0.001 * k, 0.005, 0.002 + 0.001 * k}, 0.2e-3, 2500.0, 0);
    P.v[k] = v[k] * 0.5;
  }
  for (int k = 0; k < 2000; ++k) solver.step(); // 20 ms: 10 mm at 0.5 m/s
  CHECK(solver.lost() == 3);
  REQUIRE(P.size() == 4u);
  std::vector<std::int64_t> left(P.gid.begin(), P.gid.end());
  std::sort(left.begin(), left.end());
  CHECK(left == std::vector<std::int64_t>{3, 4, 5, 6});
  // Periodic y is folded back at neighbour-list rebuilds, so at most half a skin outside.
  for (std::size_t i = 0; i < P.size(); ++i) {
    CHECK(P.x[i].x == Approx(0.002 + 0.001 * P.gid[i]).margin(1e-15));
    CHECK(P.x[i].z == Approx(0.002 + 0.001 * P.gid[i]).margin(1e-15));
    CHECK(P.x[i].y >= 0.0);
    CHECK(P.x[i].y <= 0.01 + 0.5 * s.skin);
  }
}

TEST_CASE("periodic x: a particle crossing x_hi reappears at x_lo", "[dem][solver]") {
  ensure_mpi();
  Law law;
  SolverSettings s;
  s.dt = 1e-5;
  s.gravity = {0, 0, 0};
  s.skin = 0.2e-3;
  Domain d = box({-0.005, 0, 0}, {0.005, 0.01, 0.01});
  d.periodic[0] = true;
  Solver solver(MPI_COMM_SELF, d, table(law), {}, s);
  solver.particles.add(0, {0.004, 0.005, 0.005}, 0.3e-3, 2500.0, 0);
  solver.particles.v[0] = {0.7, 0, 0};
  bool wrapped = false;
  for (int k = 0; k < 3000; ++k) {
    solver.step();
    const double x = solver.particles.x[0].x;
    // Unwrapped: 0.004 + 0.7 t, folded into [-0.005, 0.005).
    double want = 0.004 + 0.7 * solver.time;
    want -= 0.01 * std::floor((want + 0.005) / 0.01);
    // Wrapped at rebuilds only: up to half the skin past x_hi in between.
    REQUIRE(x >= -0.005);
    REQUIRE(x < 0.005 + 0.5 * s.skin + 1e-12);
    const double diff = std::remainder(x - want, 0.01);
    REQUIRE(std::abs(diff) < 1e-12);
    wrapped = wrapped || x < 0.0;
  }
  CHECK(wrapped);
  CHECK(solver.lost() == 0);
  CHECK(solver.particle_count() == 1);
  CHECK(solver.owned_count() == 1u);
}

TEST_CASE("periodic x: spheres touching across the boundary repel", "[dem][solver]") {
  ensure_mpi();
  Law law;
  law.e = 0.8;
  const double r = 0.5e-3;
  SolverSettings s;
  s.dt = t_collision(law, 0.5 * sphere_mass(r), 2 * r) / 200.0;
  s.gravity = {0, 0, 0};
  s.skin = 0.1e-3;
  auto run = [&](bool periodic, double xa, double xb) {
    Domain d = box({0, 0, 0}, {0.01, 0.01, 0.01});
    d.periodic[0] = periodic;
    Solver solver(MPI_COMM_SELF, d, table(law), {}, s);
    solver.particles.add(0, {xa, 0.005, 0.005}, r, 2500.0, 0);
    solver.particles.add(1, {xb, 0.005, 0.005}, r, 2500.0, 0);
    for (int k = 0; k < 50; ++k) solver.step();
    // The solver sorts particles by cell at rebuilds: look them up by global id.
    const auto& P = solver.particles;
    const std::size_t ia = P.gid[0] == 0 ? 0 : 1;
    return std::pair<Vec3, Vec3>{P.v[ia], P.v[1 - ia]};
  };
  // 0.1 mm overlap across x = 0 = 0.01.
  const auto [va, vb] = run(true, 0.01 - 0.45e-3, 0.45e-3);
  CHECK(va.x < 0.0);
  CHECK(vb.x > 0.0);
  CHECK(va.x == Approx(-vb.x).epsilon(1e-12));
  // The same pair in the middle of the box gives the same push.
  const auto [ra, rb] = run(false, 0.005 - 0.45e-3, 0.005 + 0.45e-3);
  CHECK(va.x == Approx(ra.x).epsilon(1e-9));
  CHECK(vb.x == Approx(rb.x).epsilon(1e-9));
  // Without the periodic side they are 9.1 mm apart and never meet.
  const auto [na, nb] = run(false, 0.01 - 0.45e-3, 0.45e-3);
  CHECK(na.x == 0.0);
  CHECK(nb.x == 0.0);
}

// Solver::owned_histories is what the GPU stepper uploads after a host step and what
// adopt_particles takes back: every pair and wall spring must survive the round trip.
TEST_CASE("owned_histories and adopt_particles carry every spring over", "[dem][solver]") {
  ensure_mpi();
  Law law;
  law.tangential = TangentialLaw::History;
  law.mu = 0.5;
  const double r = 0.5e-3;
  SolverSettings s;
  s.dt = t_collision(law, 0.5 * sphere_mass(r), 2 * r) / 50.0;
  s.rotation = true;
  s.skin = 0.2 * r;
  const Domain d = box({0, 0, 0}, {0.01, 0.01, 0.01});
  auto make = [&] {
    return std::make_unique<Solver>(MPI_COMM_SELF, d, table(law), std::vector<Wall>{floor_at(0.0)},
                                    s);
  };
  // A sliding, tumbling heap of 5 x 5 x 3 spheres settling on the floor.
  auto a = make();
  long id = 0;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i) {
        const std::size_t p = a->particles.add(
            id++,
            {0.003 + 2.02 * r * i + 0.3 * r * k, 0.003 + 2.02 * r * j, 1.01 * r + 2.02 * r * k}, r,
            2500.0, 0);
        a->particles.v[p] = {0.01, 0.004 * (j - 2), 0.0};
      }
  for (int k = 0; k < 600; ++k) a->step();
  REQUIRE(a->lost() == 0);

  ContactRows rows;
  std::vector<ContactHistory> walls;
  a->owned_histories(rows, walls);
  REQUIRE(rows.rows() == a->owned_count());
  REQUIRE(walls.size() == a->owned_count());
  // (row gid, partner gid) -> spring, and gid -> wall spring, of a solver.
  auto springs = [](const Solver& sv) {
    ContactRows rr;
    std::vector<ContactHistory> ww;
    sv.owned_histories(rr, ww);
    std::map<std::pair<std::int64_t, std::int64_t>, Vec3> out;
    for (std::size_t m = 0; m < rr.rows(); ++m) {
      const std::int64_t g = sv.particles.gid[sv.owned_indices()[m]];
      for (std::int32_t k = rr.begin(m); k < rr.end(m); ++k)
        out[{g, rr.partner(k)}] = rr.history(k).tangential;
      if (!at_rest(ww[m])) out[{g, -1}] = ww[m].tangential;
    }
    return out;
  };
  const auto before = springs(*a);
  std::size_t walls_held = 0;
  for (const auto& [key, x] : before) walls_held += key.second < 0;
  REQUIRE(before.size() > 20); // pairs in contact, seen from both sides
  REQUIRE(walls_held > 10);

  auto b = make();
  b->adopt_particles(dem::owned_particles(*a), walls, rows, a->lost());
  const auto after = springs(*b);
  REQUIRE(after.size() == before.size());
  for (const auto& [key, x] : before) {
    INFO("gid " << key.first << " partner " << key.second);
    REQUIRE(after.count(key) == 1);
    CHECK(norm(after.at(key) - x) == 0.0);
  }
  // Without the springs the same state steps on differently; with them, as the original.
  auto c = make();
  c->adopt_particles(dem::owned_particles(*a), a->lost());
  for (int k = 0; k < 50; ++k) a->step(), b->step(), c->step();
  auto by_gid = [](const Solver& sv) {
    std::map<std::int64_t, Vec3> out;
    for (const std::int32_t i : sv.owned_indices()) out[sv.particles.gid[i]] = sv.particles.v[i];
    return out;
  };
  const auto va = by_gid(*a), vb = by_gid(*b), vc = by_gid(*c);
  double db = 0.0, dc = 0.0, vmax = 0.0;
  for (const auto& [g, v] : va) {
    vmax = std::max(vmax, norm(v));
    db = std::max(db, norm(v - vb.at(g)));
    dc = std::max(dc, norm(v - vc.at(g)));
  }
  CHECK(db <= 1e-12 * vmax);
  CHECK(dc > 1e-6 * vmax);
}
