#include "core/error.hpp"
#include "mesh/motion_program.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
using mesh::ProgramMotion;

TEST_CASE("program motion: rest, approach and helix segments in closed form", "[mesh][motion]") {
  ProgramMotion m({0.0, 0.0, 1.0}, {0.0, 0.0, 0.05});
  m.append({0.5, 0.6, -0.2, 0.0});      // straight drop of 20 mm
  m.append({0.6, 1.6, -8.72e-3, 4.15}); // the thesis' 48 mm blade at 100 mm/s
  CHECK(m.end_time() == Approx(1.6));
  CHECK(m.travel_at(0.3) == 0.0);
  CHECK(m.travel_at(0.55) == Approx(-0.01));
  CHECK(m.travel_at(0.6) == Approx(-0.02));
  CHECK(m.travel_at(1.1) == Approx(-0.02 - 0.5 * 8.72e-3));
  CHECK(m.travel_at(5.0) == Approx(-0.02 - 8.72e-3));
  CHECK(m.angle_at(0.6) == 0.0);
  CHECK(m.angle_at(1.6) == Approx(4.15));
  CHECK(m.angle_at(3.0) == Approx(4.15));

  m.advance(0.3, 1e-3, {});
  CHECK(norm(m.velocity().linear) == 0.0);
  CHECK(m.pose().position.z == Approx(0.05));
  m.advance(1.1, 1e-3, {});
  CHECK(m.velocity().linear.z == Approx(-8.72e-3));
  CHECK(m.velocity().omega.z == Approx(4.15));
  CHECK(m.pose().position.z == Approx(0.05 - 0.02 - 0.5 * 8.72e-3));
  // A point on the blade tip has turned by omega (t - 0.6) about the axis.
  const Vec3 tip = m.pose().apply({0.024, 0.0, 0.05});
  CHECK(std::atan2(tip.y, tip.x) == Approx(0.5 * 4.15));
  CHECK(std::hypot(tip.x, tip.y) == Approx(0.024));
  m.advance(2.0, 1e-3, {});
  CHECK(norm(m.velocity().linear) == 0.0);
  CHECK(m.velocity().omega.z == 0.0);
}

TEST_CASE("program motion: segments are appended in time order", "[mesh][motion]") {
  ProgramMotion m({0.0, 0.0, 2.0}, {});
  m.append({1.0, 2.0, 1.0, 0.0});
  CHECK_THROWS_AS(m.append({1.5, 2.5, 1.0, 0.0}), InputError);
  CHECK_THROWS_AS(m.append({3.0, 2.5, 1.0, 0.0}), InputError);
  m.append({2.0, 3.0, -1.0, 0.0});
  CHECK(m.travel_at(10.0) == Approx(0.0).margin(1e-15)); // the axis is normalised
}
