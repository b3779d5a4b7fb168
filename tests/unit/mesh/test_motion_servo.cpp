#include "core/error.hpp"
#include "mesh/motion_servo.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
using mesh::ServoMotion;
using mesh::ServoMotionSpec;

namespace {

// A piston descending (-z) onto a bed that pushes back as a spring of stiffness k once the
// piston has travelled `touch` (travel() counts along the travel, down): the load of the last step,
// as the solver hands it.
struct SpringBed {
  double k, touch;
  mesh::Load load(const ServoMotion& m) const {
    const double depth = m.travel() - touch;
    return {{0.0, 0.0, depth > 0.0 ? k * depth : 0.0}, {}, {}};
  }
};

ServoMotionSpec piston_spec() {
  ServoMotionSpec s;
  s.travel = {0.0, 0.0, -1.0};
  s.origin = {0.0, 0.0, 0.03};
  s.target_force = 200.0; // N
  s.max_speed = 0.05;     // m/s
  s.start = 0.001;
  s.end = 0.08;
  return s;
}

} // namespace

TEST_CASE("servo motion: full speed in free travel, then the push held at the target",
          "[mesh][motion]") {
  const ServoMotionSpec spec = piston_spec();
  ServoMotion m(spec);
  const SpringBed bed{1e7, 0.0005}; // touches after 0.5 mm; 200 N at 20 um more
  const double dt = 1e-6;
  long k = 0;
  for (; (k + 1) * dt <= spec.start; ++k) m.advance((k + 1) * dt, dt, bed.load(m));
  CHECK(m.travel() == 0.0); // at rest before its window
  // Free fall of the plate onto the bed at the largest speed.
  for (; m.travel() < 0.00025 && k < 100000; ++k) m.advance((k + 1) * dt, dt, bed.load(m));
  CHECK(m.velocity().linear.z == Approx(-0.05));
  CHECK((k + 1) * dt - spec.start == Approx(0.00025 / 0.05).epsilon(1e-3));
  // On the spring the error decays as exp(-v_max k t / F), here in 0.4 ms: 25 of them later
  // the push is the target.
  for (; (k + 1) * dt < 0.021; ++k) m.advance((k + 1) * dt, dt, bed.load(m));
  CHECK(m.last_push() == Approx(200.0).epsilon(1e-9));
  CHECK(m.travel() == Approx(0.0005 + 200.0 / 1e7).epsilon(1e-9));
  CHECK(std::abs(m.velocity().linear.z) < 1e-9);
  // Never pressed harder than the target on the way (no overshoot at this gain).
  ServoMotion again(spec);
  double most = 0.0;
  for (long j = 0; (j + 1) * dt < 0.02; ++j) {
    const mesh::Load l = bed.load(again);
    most = std::max(most, l.force.z);
    again.advance((j + 1) * dt, dt, l);
  }
  CHECK(most <= 200.0 * (1.0 + 1e-12));
}

TEST_CASE("servo motion: backs off from where the servo left it", "[mesh][motion]") {
  ServoMotionSpec spec = piston_spec();
  ServoMotion m(spec);
  const SpringBed bed{1e7, 0.0005};
  m.append({0.08, 0.09, -0.1, 0.0}); // 1 mm back up (against the travel)
  const double dt = 1e-5;
  double held = 0.0;
  for (long k = 0; (k + 1) * dt <= 0.1 + 1e-12; ++k) {
    m.advance((k + 1) * dt, dt, bed.load(m));
    if (std::abs((k + 1) * dt - 0.08) < 0.5 * dt) held = m.travel();
    if (std::abs((k + 1) * dt - 0.085) < 0.5 * dt) CHECK(m.velocity().linear.z == Approx(0.1));
  }
  CHECK(held == Approx(0.00052).epsilon(1e-9));
  CHECK(m.travel() == Approx(held - 0.001).epsilon(1e-9));
  CHECK(m.pose().position.z == Approx(0.03 - held + 0.001).epsilon(1e-12));
  CHECK(m.velocity().linear.z == 0.0);
  CHECK(m.needs_load());
}

TEST_CASE("servo motion: bad specs and segments are refused", "[mesh][motion]") {
  ServoMotionSpec s = piston_spec();
  s.target_force = 0.0;
  CHECK_THROWS_AS(ServoMotion(s), InputError);
  s = piston_spec();
  s.max_speed = -1.0;
  CHECK_THROWS_AS(ServoMotion(s), InputError);
  s = piston_spec();
  s.end = 0.0;
  CHECK_THROWS_AS(ServoMotion(s), InputError);
  ServoMotion m(piston_spec());
  CHECK_THROWS_AS(m.append({0.05, 0.06, 0.1, 0.0}), InputError); // inside the window
}
