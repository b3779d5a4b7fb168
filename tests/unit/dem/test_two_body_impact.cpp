// Two-body impacts (dem::integrate_impact) against rigid-body theory.
#include "dem/contact/pair_geometry.hpp"
#include "dem/contact/pair_setup.hpp"
#include "dem/two_body_impact.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
using namespace pstac::dem;

namespace {

PairParams hertz_history(double e, double mu) {
  PairParams p;
  p.normal = NormalLaw::Hertz;
  p.tangential = TangentialLaw::History;
  p.restitution = e;
  p.friction = mu;
  derive_pair_params(p, 380e9, 0.23, INFINITY, 0.23);
  return p;
}

} // namespace

TEST_CASE("oblique impact in gross sliding follows rigid-body theory (Chung & Ooi test 4)") {
  const double r = 0.0025, m = 4000 * 4.0 / 3.0 * kPi * r * r * r, v = 3.9, mu = 0.092, e = 0.98;
  const double theta = 60.0 * kPi / 180.0;
  const PairParams p = hertz_history(e, mu);
  ImpactBody i, j;
  i.radius = r;
  i.mass = m;
  i.v = {v * std::sin(theta), 0.0, -v * std::cos(theta)};
  const double tc = undamped_contact_time(p, r, m, 0.0, 0.0, v * std::cos(theta));
  ImpactSettings s;
  s.dt = tc / 2000.0;
  s.t_max = 10.0 * tc;
  i.x = {0.0, 0.0, r + 0.5 * v * std::cos(theta) * s.dt};
  const ImpactTrace t = integrate_impact(p, i, j, s);
  REQUIRE(t.separated);
  const double vt = v * std::sin(theta), vn = v * std::cos(theta);
  CHECK(t.i.v.z / vn == Approx(e).epsilon(1e-3));
  CHECK(t.i.v.x / vt == Approx(1.0 - mu * (1.0 + e) / std::tan(theta)).epsilon(1e-4));
  CHECK(-t.i.w.y == Approx(-2.5 * mu * (1.0 + e) * vn / r).epsilon(5e-3));
}

TEST_CASE("a free target sphere conserves momentum") {
  PairParams p = hertz_history(0.8, 0.3);
  const double r = 0.002, m = 1e-4;
  ImpactBody i, j;
  i.radius = j.radius = r;
  i.mass = j.mass = m;
  i.v = {0.5, 0.0, -2.0};
  const double tc = undamped_contact_time(p, r, m, r, m, 2.0);
  ImpactSettings s;
  s.dt = tc / 1000.0;
  s.t_max = 20.0 * tc;
  i.x = Vec3{0.0, 0.0, 2.0 * r} - i.v * (0.5 * s.dt);
  const ImpactTrace t = integrate_impact(p, i, j, s);
  REQUIRE(t.separated);
  const Vec3 before = i.v * m, after = t.i.v * m + t.j.v * m;
  CHECK(after.x == Approx(before.x).margin(1e-12));
  CHECK(after.z == Approx(before.z).margin(1e-12));
}
