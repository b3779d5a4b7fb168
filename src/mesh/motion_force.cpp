#include "mesh/motion_force.hpp"

#include "core/error.hpp"

#include <cmath>

namespace pstac::mesh {

ForceMotion::ForceMotion(const ForceMotionSpec& spec) : spec_(spec), v_(spec.initial_speed) {
  spec_.axis = unit_axis(spec.axis, "force motion axis");
  if (!(spec.mass > 0.0) || !std::isfinite(spec.mass))
    throw InputError("force-controlled motion needs body_mass > 0");
  if (!std::isfinite(spec.applied_force) || !std::isfinite(spec.omega) ||
      !std::isfinite(spec.initial_speed))
    throw InputError("force-controlled motion: applied_force, omega and speed must be finite");
  update_pose(0.0);
}

void ForceMotion::update_pose(double t) {
  const Vec3& a = spec_.axis;
  pose_.rotation = spec_.omega != 0.0 ? rotation_from_axis_angle(a, spec_.omega * t) : Mat3{};
  pose_.pivot = spec_.origin;
  pose_.position = spec_.origin + a * s_;
  velocity_.linear = a * v_;
  velocity_.omega = a * spec_.omega;
  velocity_.centre = pose_.position;
}

void ForceMotion::advance(double t, double dt, const Vec3& load) {
  const Vec3& a = spec_.axis;
  const double acc = (spec_.applied_force + dot(load, a)) / spec_.mass + dot(spec_.gravity, a);
  // The dashpot -c v taken at the new speed (implicit): stable for any c dt / M.
  const double v_new = (v_ + acc * dt) / (1.0 + spec_.damping * dt / spec_.mass);
  s_ += 0.5 * (v_ + v_new) * dt;
  v_ = v_new;
  update_pose(t);
}

} // namespace pstac::mesh
