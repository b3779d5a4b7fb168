// Time-step convergence of the tangential and rolling laws with their dashpots on: an
// impact's outcome must settle as the step shrinks (issue: a Mindlin spring with a dashpot
// stored a displacement of size dt^-1/4 when the dashpot alone passed the Coulomb limit).
#include "dem/contact/pair_setup.hpp"
#include "dem/sphere.hpp"
#include "dem/two_body_impact.hpp"
#include "pstac_catch.hpp"

#include <cmath>
#include <vector>

using namespace pstac;
using namespace pstac::dem;

namespace {

struct Outcome {
  double et;   // tangential restitution of the contact point
  double spin; // final spin about the sliding axis, times the radius (m/s)
};

// A sphere of radius r hits the rigid plane z = 0 at normal speed vn with no tangential
// velocity, spinning so that its contact point slides at vs along x; `steps` steps per
// undamped contact time.
Outcome spinning_impact(const PairParams& p, double r, double rho, double vn, double vs,
                        int steps) {
  ImpactBody i, j;
  i.radius = r;
  i.mass = sphere_mass(rho, r);
  i.v = {0.0, 0.0, -vn};
  i.w = {0.0, -vs / r, 0.0}; // contact point velocity v - w_y r along x
  const double tc = undamped_contact_time(p, r, i.mass, 0.0, 0.0, vn);
  ImpactSettings s;
  s.dt = tc / steps;
  s.t_max = 20.0 * tc;
  i.x = {0.0, 0.0, r + 0.5 * vn * s.dt};
  const ImpactTrace t = integrate_impact(p, i, j, s);
  REQUIRE(t.separated);
  const double vcp = t.i.v.x - t.i.w.y * r;
  return {-vcp / vs, -t.i.w.y * r};
}

// The outcome at 500, 2000, 8000, 32000 and 128000 steps per contact: the change between the
// two finest must be small and at most a quarter of the change between the two coarsest.
void check_converges(const PairParams& p, double r, double rho, double vn, double vs, double tol_et,
                     double tol_spin) {
  std::vector<Outcome> o;
  for (int steps : {500, 2000, 8000, 32000, 128000})
    o.push_back(spinning_impact(p, r, rho, vn, vs, steps));
  for (std::size_t k = 0; k < o.size(); ++k)
    INFO("steps 500*4^" << k << ": e_t = " << o[k].et << ", spin*r = " << o[k].spin);
  const double d_first = std::fabs(o[1].et - o[0].et), d_last = std::fabs(o[4].et - o[3].et);
  const double s_first = std::fabs(o[1].spin - o[0].spin),
               s_last = std::fabs(o[4].spin - o[3].spin);
  CAPTURE(o[0].et, o[1].et, o[2].et, o[3].et, o[4].et, o[0].spin, o[4].spin);
  CHECK(d_last <= tol_et);
  CHECK(d_last <= std::max(0.25 * d_first, 1e-9));
  CHECK(s_last <= tol_spin);
  CHECK(s_last <= std::max(0.25 * s_first, 1e-9));
}

// The aluminium-alloy sphere (E 70 GPa, nu 0.33, rho 2700, R 0.1 m) on a rigid plane:
// v_n = 0.2 m/s, mu = 0.4, e = 0.5, slip speed from 3.5 mu (1 + e) v_n / v_s = 4.5.
PairParams aluminium(NormalLaw normal) {
  PairParams p;
  p.normal = normal;
  p.tangential = TangentialLaw::History;
  p.restitution = 0.5;
  p.friction = 0.4;
  p.gt_ratio = 1.0;
  p.v_max = 0.2;
  derive_pair_params(p, 70e9, 0.33, INFINITY, 0.33);
  return p;
}

constexpr double kR = 0.1, kRho = 2700.0, kVn = 0.2;
const double kVs = 3.5 * 0.4 * 1.5 * kVn / 4.5;

} // namespace

TEST_CASE("Hertz-Mindlin tangential spring with its dashpot converges in the time step") {
  check_converges(aluminium(NormalLaw::Hertz), kR, kRho, kVn, kVs, 1e-3, 1e-4);
}

TEST_CASE("linear tangential spring with its dashpot converges in the time step") {
  check_converges(aluminium(NormalLaw::Linear), kR, kRho, kVn, kVs, 1e-3, 1e-4);
}

TEST_CASE("elastic-plastic rolling spring with its dashpot converges in the time step") {
  for (NormalLaw normal : {NormalLaw::Linear, NormalLaw::Hertz}) {
    PairParams p = aluminium(normal);
    p.rolling = RollingLaw::ElasticPlastic;
    p.rolling_friction = 0.05;
    p.rolling_damping_ratio = 0.5;
    check_converges(p, kR, kRho, kVn, kVs, 1e-3, 1e-4);
  }
}

TEST_CASE("constant rolling torque converges in the time step") {
  PairParams p = aluminium(NormalLaw::Hertz);
  p.rolling = RollingLaw::ConstantTorque;
  p.rolling_friction = 0.05;
  check_converges(p, kR, kRho, kVn, kVs, 1e-3, 1e-4);
}

TEST_CASE("Coulomb slider converges in the time step") {
  for (NormalLaw normal : {NormalLaw::Linear, NormalLaw::Hertz}) {
    PairParams p = aluminium(normal);
    p.tangential = TangentialLaw::Slider;
    check_converges(p, kR, kRho, kVn, kVs, 1e-3, 1e-4);
  }
}

TEST_CASE("micro-slip tangential law with its dashpot converges in the time step") {
  for (NormalLaw normal : {NormalLaw::Linear, NormalLaw::Hertz}) {
    PairParams p = aluminium(normal);
    p.tangential = TangentialLaw::MicroSlip;
    check_converges(p, kR, kRho, kVn, kVs, 1e-3, 1e-4);
  }
}
