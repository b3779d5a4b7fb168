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
      f = bond_force(b, xi, vel, dt);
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
