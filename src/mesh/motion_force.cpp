#include "mesh/motion_force.hpp"

#include "core/error.hpp"

#include <cmath>

namespace pstac::mesh {

ForceMotion::ForceMotion(const ForceMotionSpec& spec)
    : spec_(spec), v_(spec.initial_speed), omega_(spec.omega) {
  spec_.axis = unit_axis(spec.axis, "force motion axis");
  if (!(spec.mass > 0.0) || !std::isfinite(spec.mass))
    throw InputError("force-controlled motion needs body_mass > 0");
  if (!std::isfinite(spec.applied_force) || !std::isfinite(spec.omega) ||
      !std::isfinite(spec.initial_speed))
    throw InputError("force-controlled motion: applied_force, omega and speed must be finite");
  if (!(spec.inertia >= 0.0) || !std::isfinite(spec.inertia) || !std::isfinite(spec.applied_torque))
    throw InputError("force-controlled motion: moment_of_inertia must be >= 0 and applied_torque "
                     "finite");
  update_pose(0.0);
}

void ForceMotion::update_pose(double t) {
  const Vec3& a = spec_.axis;
  // A constant spin keeps the closed form (no accumulated rounding); a driven one its angle.
  const double angle = spec_.inertia > 0.0 ? angle_ : spec_.omega * t;
  pose_.rotation = angle != 0.0 ? rotation_from_axis_angle(a, angle) : Mat3{};
  pose_.pivot = spec_.origin;
  pose_.position = spec_.origin + a * s_;
  velocity_.linear = a * v_;
  velocity_.omega = a * omega_;
  velocity_.centre = pose_.position;
}

void ForceMotion::advance(double t, double dt, const Load& load) {
  const Vec3& a = spec_.axis;
  if (spec_.inertia > 0.0) {
    // The load's torque about the axis: about its point, moved to the axis' current point.
    const double torque = dot(load.torque + cross(load.point - pose_.position, load.force), a);
    const double w_new = omega_ + (spec_.applied_torque + torque) / spec_.inertia * dt;
    angle_ += 0.5 * (omega_ + w_new) * dt;
    omega_ = w_new;
  }
  const double acc =
      (spec_.applied_force + dot(load.force, a)) / spec_.mass + dot(spec_.gravity, a);
  // The dashpot -c v taken at the new speed (implicit): stable for any c dt / M.
  const double v_new = (v_ + acc * dt) / (1.0 + spec_.damping * dt / spec_.mass);
  s_ += 0.5 * (v_ + v_new) * dt;
  v_ = v_new;
  update_pose(t);
}

} // namespace pstac::mesh
