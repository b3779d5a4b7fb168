// Force-controlled axial motion (a drill bit pushed by a load): M dv/dt = F_app + F_contact + M g.
#pragma once

#include "mesh/motion.hpp"

namespace pstac::mesh {

// The body is guided along the unit `axis` (through `origin`) and spins at a constant `omega`
// about it; only the axial speed v is free. Each step
//   a = (F_app + F_contact·axis) / M + g·axis,   v += a dt,   s += (v_old + v_new)/2 dt,
// (with a dashpot c: v_new = (v + a dt) / (1 + c dt / M), the film force -c v_new implicit),
// with F_contact the particles' force on the body during the previous step (the new one is
// not known before the body has moved: an explicit one-step lag, fine at DEM time steps) and
// F_app the applied load along the axis (negative pushes against it). With no contacts the
// body accelerates uniformly and s = v0 t + a t²/2 holds exactly (trapezoid on a linear v).
// The spin is `omega` for ever, or with a moment of inertia I > 0 free under a drive torque:
//   I dω/dt = T_app + T_load·axis   (T_load about the axis, the same explicit lag),
// the angle by the trapezoid as s (a motor held at constant torque; the load slows it).
struct ForceMotionSpec {
  Vec3 axis{0.0, 0.0, 1.0};
  Vec3 origin;
  double applied_force = 0.0;  // N along axis
  double mass = 0.0;           // kg, > 0
  Vec3 gravity;                // m/s², only its axial part acts
  double initial_speed = 0.0;  // m/s along axis
  double omega = 0.0;          // rad/s about axis (the initial spin when inertia > 0)
  double damping = 0.0;        // N s/m: a dashpot -damping v on the axial speed (a fluid film)
  double inertia = 0.0;        // kg m² about axis; 0: the spin stays omega
  double applied_torque = 0.0; // N m about axis (right-handed), when inertia > 0
};

class ForceMotion : public Motion {
public:
  explicit ForceMotion(const ForceMotionSpec& spec);
  std::string kind() const override { return "force"; }
  void advance(double t, double dt, const Load& load) override;
  bool needs_load() const override { return true; }
  double axial_speed() const { return v_; }
  double axial_travel() const { return s_; }
  double spin() const { return omega_; } // rad/s about axis

private:
  void update_pose(double t);
  ForceMotionSpec spec_;
  double v_ = 0.0, s_ = 0.0;
  double omega_ = 0.0, angle_ = 0.0;
};

} // namespace pstac::mesh
