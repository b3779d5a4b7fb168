// Tangential spring with history: stick, slip, rescaling, frame rotation and stiffnesses.
#include "dem/contact/contact_law.hpp"
#include "dem/contact/pair_setup.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
using namespace pstac::dem;

namespace {

ContactInput wall_input(double overlap, const Vec3& v_rel, double dt) {
  ContactInput c{};
  c.n = {0, 0, 1};
  c.overlap = overlap;
  c.r_i = 1e-3;
  c.r_j = 0.0;
  c.m_i = 1e-5;
  c.m_j = 0.0;
  c.v_rel = v_rel;
  c.dt = dt;
  return c;
}

PairParams linear_history(double mu) {
  PairParams p;
  p.kn_fixed = 1000.0;
  p.restitution = 1.0;
  p.friction = mu;
  p.tangential = TangentialLaw::History;
  derive_pair_params(p, 0, 0, 0, 0);
  return p;
}

} // namespace

TEST_CASE("history spring sticks, then slides at mu |Fn| with a rescaled spring", "[contact]") {
  const PairParams p = linear_history(0.5);
  const double kt = 2.0 / 7.0 * 1000.0, overlap = 1e-5, dt = 1e-6;
  const double fn = 1000.0 * overlap, limit = 0.5 * fn; // 5e-3 N
  ContactHistory h{};
  const Vec3 vt{1e-3, 0, 0};
  // Stick: Ft = -kt Σ v_t dt, growing linearly.
  for (int k = 1; k <= 5; ++k) {
    const ContactOutput out = contact_force(p, wall_input(overlap, vt, dt), h);
    CHECK_FALSE(out.sliding);
    CHECK(h.tangential.x == Approx(k * 1e-9).epsilon(1e-12));
    CHECK(out.force.x == Approx(-kt * k * 1e-9).epsilon(1e-12));
    CHECK(out.force.z == Approx(fn));
  }
  // Slip: a large step overshoots the limit; force capped, spring rescaled to match.
  const ContactOutput out = contact_force(p, wall_input(overlap, {100.0, 0, 0}, dt), h);
  CHECK(out.sliding);
  CHECK(out.force.x == Approx(-limit).epsilon(1e-13));
  CHECK(-kt * h.tangential.x == Approx(-limit).epsilon(1e-13));
  // Reversal: sticks again at once, and the force falls from the limit by kt Δξ.
  const ContactOutput back = contact_force(p, wall_input(overlap, {-1e-3, 0, 0}, dt), h);
  CHECK_FALSE(back.sliding);
  CHECK(back.force.x == Approx(-limit + kt * 1e-9).epsilon(1e-12));
}

TEST_CASE("history with a dashpot: sliding, the spring alone holds the limit", "[contact]") {
  PairParams p = linear_history(0.3);
  p.restitution = 0.5;
  p.gt_ratio = 1.0;
  derive_pair_params(p, 0, 0, 0, 0);
  ContactHistory h{};
  const double overlap = 1e-5, dt = 1e-6;
  const Vec3 vt{0.0, 2.0, 0.0};
  const ContactOutput out = contact_force(p, wall_input(overlap, vt, dt), h);
  const double m = 1e-5;
  const double beta = 2.0 * p.damping_ratio * std::sqrt(1000.0 * m);
  const double limit = 0.3 * 1000.0 * overlap; // v_n = 0: no normal dashpot force
  CHECK(out.sliding);
  CHECK(out.force.y == Approx(-limit).epsilon(1e-13));
  const double kt = 2.0 / 7.0 * 1000.0;
  // Here the dashpot alone passes the limit (beta |v_t| > limit). The spring is reset to carry
  // the limited force by itself, so it never holds more than the limit and points against the
  // slip; spring + dashpot would have stored (beta |v_t| - limit)/kt the wrong way round.
  REQUIRE(beta * 2.0 > limit);
  CHECK(-kt * h.tangential.y == Approx(-limit).epsilon(1e-12));
  // A slow reversal sticks at once: the force falls from the limit by the spring's and the
  // dashpot's share, so it starts from the limit, not from beyond it.
  const double back = -1e-3;
  const ContactOutput stick = contact_force(p, wall_input(overlap, {0, back, 0}, dt), h);
  CHECK_FALSE(stick.sliding);
  CHECK(stick.force.y == Approx(-limit - kt * back * dt - beta * back).epsilon(1e-12));
}

TEST_CASE("history spring turns with the contact normal, keeping its length", "[contact]") {
  Vec3 xi{1e-6, 0, 0};
  const Vec3 n{std::sin(0.1), 0, std::cos(0.1)}; // the pair has rolled by 0.1 rad
  rotate_into_tangent_plane(xi, n);
  CHECK(norm(xi) == Approx(1e-6).epsilon(1e-14));
  CHECK(std::fabs(dot(xi, n)) < 1e-20);
  CHECK(xi.x > 0.0);
  // Already in the plane: untouched, bit for bit.
  Vec3 in_plane{0, 3e-7, 0};
  rotate_into_tangent_plane(in_plane, n);
  CHECK(in_plane.y == 3e-7);
  CHECK(in_plane.x == 0.0);
}

TEST_CASE("tangential stiffness: kt_ratio Kn (linear), 8 G* sqrt(R* δ) (Hertz)", "[contact]") {
  const double overlap = 2e-6, dt = 1e-7;
  const Vec3 vt{1e-4, 0, 0};
  {
    PairParams p = linear_history(1.0);
    p.kt_ratio = 0.4;
    ContactHistory h{};
    CHECK(contact_force(p, wall_input(overlap, vt, dt), h).force.x ==
          Approx(-0.4 * 1000.0 * 1e-11).epsilon(1e-12));
  }
  {
    PairParams p;
    p.normal = NormalLaw::Hertz;
    p.tangential = TangentialLaw::History;
    p.restitution = 1.0;
    p.friction = 1.0;
    derive_pair_params(p, 70e9, 0.33, 70e9, 0.33);
    ContactHistory h{};
    const ContactInput c = sphere_sphere_contact({0, 0, 3e-3 - overlap}, 3e-3 - overlap, 1e-3, 2e-3,
                                                 1e-5, 8e-5, vt, {}, {}, {}, dt);
    const double kt = 8.0 * p.g_star * std::sqrt(2e-3 / 3.0 * overlap);
    CHECK(mindlin_stiffness(p, 2e-3 / 3.0, overlap) == Approx(kt).epsilon(1e-14));
    CHECK(contact_force(p, c, h).force.x == Approx(-kt * 1e-11).epsilon(1e-10));
  }
}
