// Prescribed and force-driven rigid motions of mesh bodies: the interface and the constant ones.
#pragma once

#include "mesh/pose.hpp"

#include <string>

namespace pstac::mesh {

// What acts on a body during a step (the particles' contacts, a fluid's load), summed over
// ranks: the force, and the torque about `point` (a point in space at the body's current pose).
struct Load {
  Vec3 force;
  Vec3 torque;
  Vec3 point;
};

class Motion {
public:
  virtual ~Motion() = default;
  virtual std::string kind() const = 0;
  // Moves the body to time t (from t - dt) under the load of the last step; only
  // force-controlled motions read it.
  virtual void advance(double t, double dt, const Load& load) = 0;
  // True when advance() reads `load` (the caller then has to sum it over ranks each step).
  virtual bool needs_load() const { return false; }
  // False only for a body that never leaves its reference pose (no re-posing needed).
  virtual bool moves() const { return true; }

  const Pose& pose() const { return pose_; }
  const RigidVelocity& velocity() const { return velocity_; }

protected:
  Pose pose_;
  RigidVelocity velocity_;
};

// Constant translation velocity plus constant spin `omega` (rad/s, right-handed) about the
// unit `axis` through `origin`; the axis travels with the body. The pose at t is the closed
// form (rotation by omega t about the axis, origin moved by velocity t), not a sum of steps,
// so it carries no accumulated rounding. Velocity, helical and roller motions are all this.
class ConstantMotion : public Motion {
public:
  ConstantMotion(const Vec3& velocity, const Vec3& axis, double omega, const Vec3& origin,
                 std::string kind = "velocity");
  std::string kind() const override { return kind_; }
  void advance(double t, double dt, const Load& load) override;
  bool moves() const override { return moves_; }
  // Pose and velocity at time t (what advance(t, ...) sets).
  void set_time(double t);

private:
  Vec3 v_, axis_, origin_;
  double omega_;
  bool moves_;
  std::string kind_;
};

// A body that stays where it was placed.
ConstantMotion fixed_motion();

// Rheometer blade (thesis §6.4.2): the blade tip, at radius R, moves at `tip_speed` along a
// helix of angle α to the plane normal to the axis. Split into its parts: the tangential
// v_tip cos α gives the spin ω = v_tip cos α / R, the axial v_tip sin α the travel along the
// axis (α < 0: against the axis, downward for axis +z, as the thesis' -5°). For the thesis'
// 23.5 mm blade at 100 mm/s and -5°: ω = 8.48 rad/s, 8.72 mm/s downward. A negative tip speed
// spins the other way (left-handed about the axis) with the same axial travel.
struct HelicalRates {
  double omega;       // rad/s about the axis (sign: right-handed)
  double axial_speed; // m/s along the axis (negative: against it)
};
HelicalRates helical_rates(double tip_speed, double blade_radius, double helix_angle);
ConstantMotion helical_motion(double tip_speed, double blade_radius, double helix_angle,
                              const Vec3& axis, const Vec3& origin);

// Spreading roller: travels at `speed` along `direction` while spinning at `omega` about its
// own `axis` through `origin` (the axis travels with it).
ConstantMotion roller_motion(double speed, const Vec3& direction, const Vec3& axis, double omega,
                             const Vec3& origin);

// Unit vector of `v`; throws InputError naming `what` when v is zero or not finite.
Vec3 unit_axis(const Vec3& v, const std::string& what);

} // namespace pstac::mesh
