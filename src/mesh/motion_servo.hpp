// Stress-controlled piston: a plate pressed along a line by a velocity servo that holds the
// particles' push on it at a target force, then prescribed segments (a back-off) from there.
#pragma once

#include "mesh/motion_program.hpp"

namespace pstac::mesh {

// During the servo window [start, end) the body travels along the unit `travel` at
//   v = max_speed * clamp((target_force - F) / target_force, -1, 1),
// F = -load.force · travel the particles' push against the travel during the previous step
// (summed over ranks; the explicit one-step lag of every load-driven motion). This is the servo
// of PFC's sample genesis: a speed proportional to the stress error, capped. With N contacts of
// stiffness k on the plate the error shrinks by max_speed N k dt / target_force per step, far
// below 1 for DEM time steps and compaction speeds, so it creeps onto the target without
// overshoot. Before `start` the body rests; after `end` it keeps the servo's travel and follows
// `after` (ProgramMotion segments along the same travel, appended with append()).
struct ServoMotionSpec {
  Vec3 travel{0.0, 0.0, -1.0};
  Vec3 origin;
  double target_force = 0.0; // N, > 0
  double max_speed = 0.0;    // m/s, > 0
  double start = 0.0, end = 0.0;
};

class ServoMotion : public Motion {
public:
  explicit ServoMotion(const ServoMotionSpec& spec);
  std::string kind() const override { return "servo"; }
  void advance(double t, double dt, const Load& load) override;
  bool needs_load() const override { return true; }
  // Segments after the servo window (start >= the window's end).
  void append(const ProgramMotion::Segment& s);
  // Travel so far along `travel` (m) and the push F read at the last step of the window (N).
  double travel() const { return servo_travel_ + after_.travel_at(t_); }
  double last_push() const { return push_; }
  double target_force() const { return spec_.target_force; }

private:
  void set_pose(double t, double speed);
  ServoMotionSpec spec_;
  ProgramMotion after_; // at the origin: only its travel_at() is used
  double servo_travel_ = 0.0, push_ = 0.0, t_ = 0.0;
};

} // namespace pstac::mesh
