#include "mesh/motion_servo.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

namespace pstac::mesh {

ServoMotion::ServoMotion(const ServoMotionSpec& spec) : spec_(spec), after_(spec.travel, {}) {
  spec_.travel = unit_axis(spec.travel, "servo motion travel direction");
  if (!(spec.target_force > 0.0) || !std::isfinite(spec.target_force))
    throw InputError("servo motion: the target force must be finite and > 0");
  if (!(spec.max_speed > 0.0) || !std::isfinite(spec.max_speed))
    throw InputError("servo motion: the largest speed must be finite and > 0");
  if (!(spec.end >= spec.start))
    throw InputError("servo motion: the servo window must end after it starts");
  set_pose(0.0, 0.0);
}

void ServoMotion::append(const ProgramMotion::Segment& s) {
  if (s.start < spec_.end - 1e-15)
    throw InputError("servo motion: a segment starts before the servo window ends");
  after_.append(s);
}

void ServoMotion::set_pose(double t, double speed) {
  t_ = t;
  pose_.rotation = Mat3{};
  pose_.pivot = spec_.origin;
  pose_.position = spec_.origin + spec_.travel * travel();
  velocity_ = {};
  velocity_.linear = spec_.travel * speed;
  velocity_.centre = pose_.position;
}

void ServoMotion::advance(double t, double dt, const Load& load) {
  // The step (t - dt, t] is in the window when its middle is.
  const double mid = t - 0.5 * dt;
  double speed = 0.0;
  if (mid >= spec_.start && mid < spec_.end) {
    push_ = -dot(load.force, spec_.travel);
    const double error = (spec_.target_force - push_) / spec_.target_force;
    speed = spec_.max_speed * std::clamp(error, -1.0, 1.0);
    servo_travel_ += speed * dt;
  } else if (mid >= spec_.end) {
    after_.set_time(t);
    speed = dot(after_.velocity().linear, spec_.travel);
  }
  set_pose(t, speed);
}

} // namespace pstac::mesh
