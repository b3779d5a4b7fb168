// Bonded-particle model (eqs. 10.1-10.6): the law's force and strength from its formulas, a
// pair pulled apart breaking at the formula's force (in tension and in shear), and a bonded
// pair in the solver that holds below the critical speed and breaks above it, leaving with the
// speed energy conservation gives.
#include "dem/bonds.hpp"
#include "dem/solver.hpp"
#include "ensure_mpi.hpp"
#include "pstac_catch.hpp"

#include <cmath>
#include <memory>
#include <numbers>

using namespace pstac;
using namespace pstac::dem;

namespace {

constexpr double kPiTest = std::numbers::pi;

// Table 10.1's grains: 500 um, 2650 kg/m3; V_max and Delta_max/phi of the linear law.
constexpr double kR = 0.25e-3, kRho = 2650.0, kVmax = 0.05, kRatio = 0.005;

double grain_mass() {
  return kRho * 4.0 / 3.0 * kPiTest * kR * kR * kR;
}

MaterialTable rock_table() {
  MaterialTable t;
  t.materials.push_back({"sandstone", kRho, 0.0, 0.3});
  PairParams p;
  p.normal = NormalLaw::Linear;
  p.restitution = 0.8;
  p.damping_ratio = 0.0; // an undamped contact: the energy check below is exact
  p.friction = 0.3;
  p.v_max = kVmax;
  p.delta_max_ratio = kRatio;
  p.defined = true;
  t.pairs.assign(1, p);
  return t;
}

// K_bond, sigma_bond,max and sigma_bond for a pair of grains at centre distance d0, written
// out from eqs. 10.1-10.4 rather than taken from the library.
struct Expected {
  double kb, strength;
};
Expected expected(double d0, double gamma, double lambda) {
  const double m_eq = 0.5 * grain_mass(), phi = 2.0 * kR;
  const double kn = m_eq * std::pow(kVmax / (kRatio * phi), 2); // eq. 10.2
  const double kb = gamma * kn;                                 // eq. 10.1
  const double smax = lambda * kb * kRatio * phi;               // eq. 10.4
  return {kb, phi / d0 * smax};                                 // eq. 10.3
}

} // namespace

TEST_CASE("a bonded pair pulled apart breaks at the formula's force", "[dem][bonds]") {
  const double d0 = 1.04 * 2.0 * kR;
  const Expected e = expected(d0, 0.8, 20.0);
  for (const bool shear : {false, true}) {
    INFO((shear ? "sheared" : "pulled"));
    BondState b;
    b.length0 = d0;
    b.stiffness = e.kb;
    b.strength = e.strength;
    // j fixed at the origin, i moving away along x (pulled) or along y (sheared) at 1 mm/s.
    const double v = 1e-3, dt = 1e-7;
    double peak = 0.0;
    BondForce f;
    Vec3 xi{d0, 0.0, 0.0};
    long steps = 0;
    double worst = 0.0; // largest |F_x + K_bond s| / (K_bond |s|) while pulled
    for (; steps < 10000000; ++steps) {
      const Vec3 vel = shear ? Vec3{0.0, v, 0.0} : Vec3{v, 0.0, 0.0};
      xi += vel * dt;
      f = bond_force(b, {xi, vel, {}, {}, kR, kR}, dt);
      if (f.broken) break;
      peak = std::max(peak, norm(f.force));
      if (!shear && f.stretch > 0.0)
        worst = std::max(worst, std::fabs(f.force.x + e.kb * f.stretch) / (e.kb * f.stretch));
    }
    CHECK(worst < 1e-12);
    REQUIRE(f.broken);
    CHECK(f.by_tension == !shear);
    // The largest force held is the strength, less at most one step's increment.
    INFO("peak " << peak << " N, strength " << e.strength << " N, after " << steps << " steps");
    CHECK(peak < e.strength);
    CHECK(peak > e.strength - 1.01 * e.kb * v * dt);
  }
}

TEST_CASE("a bonded pair in the solver holds below the critical speed and breaks above it",
          "[dem][bonds]") {
  ensure_mpi();
  // Two grains 4 % of a diameter apart (no contact), bonded, then sent apart at v_rel. The
  // undamped bond stores 1/2 K_bond s^2: it breaks iff 1/2 m_eq v_rel^2 > 1/2 K_bond s_b^2 with
  // s_b = strength / K_bond, and the pair then leaves at sqrt(v_rel^2 - K_bond s_b^2 / m_eq).
  const double d0 = 1.04 * 2.0 * kR;
  const Expected e = expected(d0, 0.8, 20.0);
  const double m = grain_mass(), m_eq = 0.5 * m;
  const double sb = e.strength / e.kb;
  const double v_crit = sb * std::sqrt(e.kb / m_eq);
  for (const double factor : {0.9, 1.2}) {
    INFO("v_rel = " << factor << " v_crit (" << v_crit << " m/s)");
    SolverSettings s;
    // The bond's period 2 pi sqrt(m_eq / K_bond) is 0.35 ms: 1750 steps per period keep the
    // stretch at the break within 0.3 % of s_b, and so the leaving speed within 1 %.
    s.dt = 2e-7;
    s.gravity = {0, 0, 0};
    s.skin = 0.2 * kR;
    Domain dom;
    dom.lo = {-2e-3, -2e-3, -2e-3};
    dom.hi = {2e-3, 2e-3, 2e-3};
    Solver solver(MPI_COMM_SELF, dom, rock_table(), {}, s);
    auto owned_bonds = std::make_unique<BondSet>(dom, rock_table(), BondParams{});
    BondSet* bonds = owned_bonds.get();
    solver.add_contributor(std::move(owned_bonds));
    solver.particles.add(0, {-0.5 * d0, 0, 0}, kR, kRho, 0);
    solver.particles.add(1, {0.5 * d0, 0, 0}, kR, kRho, 0);
    solver.step(); // the first rebuild; nothing moves yet
    REQUIRE(bonds->bond(solver.particles, 1.1) == 1);
    REQUIRE(bonds->bonds().front().state.strength == Approx(e.strength).epsilon(1e-12));
    const double v_rel = factor * v_crit;
    for (std::size_t i = 0; i < 2; ++i)
      solver.particles.v[i] = {(solver.particles.gid[i] == 0 ? -0.5 : 0.5) * v_rel, 0, 0};
    const double period = 2.0 * kPiTest * std::sqrt(m_eq / e.kb);
    for (long k = 0; k * s.dt < 3.0 * period; ++k) solver.step();
    bonds->reduce(MPI_COMM_SELF);
    const auto& P = solver.particles;
    const double v_sep = std::fabs(P.v[0].x - P.v[1].x);
    if (factor < 1.0) {
      CHECK(bonds->counts().intact == 1);
      CHECK(bonds->counts().broken_tension == 0);
      CHECK(std::fabs(norm(P.x[0] - P.x[1]) - d0) <= 1.001 * sb);
    } else {
      CHECK(bonds->counts().intact == 0);
      CHECK(bonds->counts().broken_tension == 1);
      const double v_after = std::sqrt(v_rel * v_rel - e.kb * sb * sb / m_eq);
      INFO("separation speed " << v_sep << " m/s, energy conservation gives " << v_after);
      CHECK(v_sep == Approx(v_after).epsilon(0.01));
    }
  }
}

TEST_CASE("bond distance below contact is refused", "[dem][bonds]") {
  Domain dom;
  dom.hi = {1, 1, 1};
  BondSet b(dom, rock_table(), BondParams{});
  ParticleStore p;
  CHECK_THROWS_WITH(b.bond(p, 0.9), Catch::Contains("below contact"));
}

TEST_CASE("a bonded cantilever: Euler-Bernoulli with rotation, a shear beam without",
          "[dem][bonds][beam]") {
  ensure_mpi();
  // A 3 x 3 bundle of bonded chains, simple cubic at spacing s = 1.04 diameters, 22 layers
  // along x; the first two layers fixed (the clamp at layer 1), the other 20 free (L = 20 s),
  // under a weak gravity g along -z. Only face neighbours are bonded (reach 1.1 diameters).
  // Each chain carries axial force K_bond s eps, so EI = K_bond s sum(z_i^2) = 6 K_bond s^3,
  // and the layers' shear springs give GA = 9 K_bond s. With q = 9 m g / s:
  // - grains that rotate: the tip deflects q L^4 / (8 EI) in bending plus q L^2 / (2 GA) in
  //   shear (0.7 % of the bending part here): Euler-Bernoulli;
  // - the thesis' grains (no rotation): a bond turning with the beam is sheared by it, so the
  //   shear springs carry the slope itself; the sections stay upright (turning them would shear
  //   the bonds within each layer) and the beam deflects as a shear beam, q L^2 / (2 GA) in the
  //   continuum, about 140 times stiffer than Euler-Bernoulli here.
  const double s_ = 1.04 * 2.0 * kR;
  const int layers = 22, clamp = 2;
  const double g = 0.5;
  const Expected e = expected(s_, 0.8, 20.0);
  const double m = grain_mass();
  const double ei = 6.0 * e.kb * s_ * s_ * s_, ga = 9.0 * e.kb * s_;
  const double q = 9.0 * m * g / s_, len = (layers - clamp) * s_;
  const double bending = q * std::pow(len, 4) / (8.0 * ei), shear = q * len * len / (2.0 * ga);
  // The first bending mode's period 2 pi / (3.516 sqrt(EI / (mu L^4))), mu = 9 m / s.
  const double period = 2.0 * kPiTest / (3.516 * std::sqrt(ei / (9.0 * m / s_ * std::pow(len, 4))));
  // The shear beam of 20 layers exactly: the bond after layer j from the tip carries j layers'
  // weight, so the tip drops sum_j j m g / K_bond = 210 m g / K_bond (the continuum's 200).
  const int n_free = layers - clamp;
  const double shear_discrete = 0.5 * n_free * (n_free + 1) * m * g / e.kb;
  for (const bool rotation : {true, false}) {
    const double expected_tip = rotation ? bending + shear : shear_discrete;
    SolverSettings st;
    st.gravity = {0, 0, -g};
    st.rotation = rotation;
    st.skin = 0.2 * kR;
    st.dt = 5e-6; // 70 steps per period of one bond
    Domain dom;
    dom.lo = {-2e-3, -3e-3, -4e-3};
    dom.hi = {layers * s_ + 2e-3, 3e-3, 3e-3};
    Solver solver(MPI_COMM_SELF, dom, rock_table(), {}, st);
    BondParams bp;
    bp.damping_ratio = 0.3; // to come to rest
    auto owned_bonds = std::make_unique<BondSet>(dom, rock_table(), bp);
    BondSet* bonds = owned_bonds.get();
    solver.add_contributor(std::move(owned_bonds));
    for (int ix = 0; ix < layers; ++ix)
      for (int iy = -1; iy <= 1; ++iy)
        for (int iz = -1; iz <= 1; ++iz)
          solver.particles.add((ix * 3 + iy + 1) * 3 + iz + 1, {(ix + 0.5) * s_, iy * s_, iz * s_},
                               kR, kRho, 0, ix < clamp ? kFixed : 0u);
    solver.step();
    REQUIRE(bonds->bond(solver.particles, 1.1) == 3L * 9 * layers - 9 - 2L * 3 * layers);
    // 12 periods of the rotating beam's first mode (the shear beam's is shorter). The bond
    // dashpots damp that slow mode little (their damping acts at the bonds' own frequency),
    // so the static deflection is the tip's mean over the last 4 periods: a beam loaded at
    // rest oscillates about its static shape.
    const auto& P = solver.particles;
    auto tip_now = [&] {
      double z = 0.0;
      for (std::size_t i = 0; i < P.size(); ++i)
        if (P.gid[i] / 9 == layers - 1) z += P.x[i].z / 9.0; // the layer started at z = 0
      return z;
    };
    double tip = 0.0;
    long samples = 0;
    for (long k = 0; k * st.dt < 12.0 * period; ++k) {
      solver.step();
      if (k * st.dt >= 8.0 * period) {
        tip += tip_now();
        ++samples;
      }
    }
    tip /= static_cast<double>(samples);
    double vmax = 0.0;
    for (std::size_t i = 0; i < P.size(); ++i) vmax = std::max(vmax, norm(P.v[i]));
    bonds->reduce(MPI_COMM_SELF);
    INFO((rotation ? "rotation on" : "rotation off (the thesis)")
         << ": tip deflection " << -tip * 1e6 << " um, expected " << expected_tip * 1e6
         << " um (continuum bending " << bending * 1e6 << ", shear " << shear * 1e6
         << ", discrete shear " << shear_discrete * 1e6 << "; L = " << len * 1e3
         << " mm), largest speed " << vmax << " m/s");
    CHECK(bonds->counts().broken_tension + bonds->counts().broken_shear == 0);
    // The shear beam against its exact discrete sum: 1 %. The bending beam against the
    // continuum: 20 layers make a discrete beam, whose corrections go as 1/N = 5 % (rigid
    // layers joined by bending springs would deflect 6.7 % more than the continuum): 5 %.
    CHECK(-tip == Approx(expected_tip).epsilon(rotation ? 0.05 : 0.01));
  }
}

// The parallel bond (Potyondy & Cundall 2004), from its formulas: R̄ = λ̄ min(r), A = π R̄²,
// I = π R̄⁴ / 4, J = 2 I, k̄_n = Ē / (r_i + r_j), k̄_s = k̄_n / ratio; peak stresses
// σ = F_n / A + |M_b| R̄ / I and τ = |F_s| / A + |M_t| R̄ / J.
namespace {

ParallelBondParams rock_parallel() {
  ParallelBondParams p;
  p.radius_factor = 0.8;
  p.modulus = 1e8;
  p.stiffness_ratio = 2.5;
  p.tensile_strength = 2e6;
  p.shear_strength = 3e6;
  return p;
}

} // namespace

TEST_CASE("a parallel bond breaks at its strength in tension, shear, bending and twist, never "
          "in compression",
          "[dem][bonds][parallel]") {
  const ParallelBondParams p = rock_parallel();
  const double rb = 0.8 * kR, area = kPiTest * rb * rb, inertia = kPiTest * std::pow(rb, 4) / 4;
  const double kn = p.modulus / (2 * kR);
  const double d0 = 1.02 * 2.0 * kR, dt = 1e-7;
  enum Load { Pull, Shear, Bend, Twist, Push };
  for (const Load load : {Pull, Shear, Bend, Twist, Push}) {
    INFO("load " << static_cast<int>(load));
    BondState b;
    b.length0 = d0;
    b.stiffness = parallel_bond_stiffness(p, kR, kR);
    CHECK(b.stiffness == Approx(kn * area).epsilon(1e-14));
    // i moves at a steady rate (j stays at the origin), or the two turn at opposite rates
    // about y (bend) or x (twist), which leaves the bond point's ends together: a pure moment.
    const double v = 1e-3, w = 1.0;
    Vec3 xi{d0, 0.0, 0.0};
    BondForce f;
    double peak_force = 0.0, peak_moment = 0.0;
    long steps = 0;
    for (; steps < 2000000; ++steps) {
      const Vec3 vel = load == Pull    ? Vec3{v, 0, 0}
                       : load == Push  ? Vec3{-v, 0, 0}
                       : load == Shear ? Vec3{0, v, 0}
                                       : Vec3{};
      const Vec3 spin = load == Bend ? Vec3{0, w, 0} : load == Twist ? Vec3{w, 0, 0} : Vec3{};
      xi += vel * dt;
      f = parallel_bond_force(b, p, {xi, vel, spin, spin * -1.0, kR, kR}, dt);
      if (f.broken) break;
      // Sheared, the bond also stretches a little (the line of centres tilts): its strength
      // bounds the shear part, across the line.
      const Vec3 n = xi * (1.0 / norm(xi));
      const Vec3 part = load == Shear ? f.force - n * dot(f.force, n) : f.force;
      peak_force = std::max(peak_force, norm(part));
      peak_moment = std::max(peak_moment, norm(f.torque_i));
      if (load == Push && d0 - xi.x > 0.2 * d0) break;
    }
    if (load == Push) {
      CHECK_FALSE(f.broken); // squeezed by a fifth of its length and still whole
      continue;
    }
    REQUIRE(f.broken);
    CHECK(f.by_tension == (load == Pull || load == Bend));
    INFO("steps " << steps << ", peak force " << peak_force << " N, peak moment " << peak_moment);
    switch (load) {
    case Pull:
      CHECK(peak_force == Approx(p.tensile_strength * area).epsilon(1e-3));
      break;
    case Shear:
      CHECK(peak_force == Approx(p.shear_strength * area).epsilon(1e-3));
      break;
    case Bend:
      CHECK(peak_moment == Approx(p.tensile_strength * inertia / rb).epsilon(1e-3));
      break;
    case Twist:
      CHECK(peak_moment == Approx(p.shear_strength * 2 * inertia / rb).epsilon(1e-3));
      break;
    default:
      break;
    }
  }
}

TEST_CASE("a chain of parallel-bonded grains bends like an Euler-Bernoulli cantilever",
          "[dem][bonds][parallel][beam]") {
  ensure_mpi();
  // One chain of 22 grains at spacing s = 1.02 diameters along x, the first two fixed, under a
  // weak gravity: each bond is a beam element of bending stiffness k̄_n I per radian, so
  // EI = k̄_n I s, and of shear stiffness GA = k̄_s A s; the tip deflects
  // q L^4 / (8 EI) + q L^2 / (2 GA) with q = m g / s, L = 20 s.
  const ParallelBondParams p = rock_parallel();
  const double s_ = 1.02 * 2.0 * kR;
  const int layers = 22, clamp = 2;
  const double g = 2.0, m = grain_mass();
  const double rb = 0.8 * kR, area = kPiTest * rb * rb, inertia = kPiTest * std::pow(rb, 4) / 4;
  const double kn = p.modulus / (2 * kR), ks = kn / p.stiffness_ratio;
  const double ei = kn * inertia * s_, ga = ks * area * s_;
  const double q = m * g / s_, len = (layers - clamp) * s_;
  const double expected_tip = q * std::pow(len, 4) / (8.0 * ei) + q * len * len / (2.0 * ga);
  const double period = 2.0 * kPiTest / (3.516 * std::sqrt(ei / (m / s_ * std::pow(len, 4))));
  SolverSettings st;
  st.gravity = {0, 0, -g};
  st.rotation = true;
  st.skin = 0.2 * kR;
  st.dt = 0.02 * kPiTest * std::sqrt(0.5 * m / (kn * area));
  Domain dom;
  dom.lo = {-2e-3, -2e-3, -6e-3};
  dom.hi = {layers * s_ + 2e-3, 2e-3, 2e-3};
  Solver solver(MPI_COMM_SELF, dom, rock_table(), {}, st);
  BondParams bp;
  bp.damping_ratio = 0.3;
  auto owned_bonds = std::make_unique<BondSet>(dom, rock_table(), bp, p);
  BondSet* bonds = owned_bonds.get();
  solver.add_contributor(std::move(owned_bonds));
  for (int ix = 0; ix < layers; ++ix)
    solver.particles.add(ix, {(ix + 0.5) * s_, 0.0, 0.0}, kR, kRho, 0, ix < clamp ? kFixed : 0u);
  solver.step();
  REQUIRE(bonds->bond(solver.particles, 1.1) == layers - 1);
  const auto& P = solver.particles;
  double tip = 0.0;
  long samples = 0;
  for (long k = 0; k * st.dt < 12.0 * period; ++k) {
    solver.step();
    if (k * st.dt >= 8.0 * period) {
      for (std::size_t i = 0; i < P.size(); ++i)
        if (P.gid[i] == layers - 1) tip += P.x[i].z;
      ++samples;
    }
  }
  tip /= static_cast<double>(samples);
  bonds->reduce(MPI_COMM_SELF);
  INFO("tip deflection " << -tip * 1e6 << " um, Euler-Bernoulli with shear " << expected_tip * 1e6
                         << " um; period " << period << " s, dt " << st.dt << " s");
  CHECK(bonds->counts().broken_tension + bonds->counts().broken_shear == 0);
  // A chain of 20 rigid links joined by bending springs deflects more than the continuum by
  // terms of order 1/N: 5 %.
  CHECK(-tip == Approx(expected_tip).epsilon(0.05));
}

TEST_CASE("a grain without bonds travels as an empty block, which restores to nothing",
          "[dem][bonds]") {
  // Checkpoints and sample files write a block per grain and contributor; a loose grain's bond
  // block is empty, and reading it back must not fail (it did before).
  Domain dom;
  dom.lo = {-1e-3, -1e-3, -1e-3};
  dom.hi = {1e-3, 1e-3, 1e-3};
  BondSet bonds(dom, rock_table(), BondParams{});
  CHECK_NOTHROW(bonds.put_particle_state(7, std::span<const double>{}));
  const std::vector<double> cut = {0.0};
  CHECK_THROWS(bonds.put_particle_state(7, cut)); // a damaged block still is an error
  CHECK(bonds.bonds().empty());
}
