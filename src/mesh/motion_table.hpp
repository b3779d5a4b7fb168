// Motion from a time table of velocities (CSV), linearly interpolated, pose integrated exactly.
#pragma once

#include "mesh/motion.hpp"

#include <string>
#include <vector>

namespace pstac::mesh {

// y(t) through the points (t_k, y_k), linear between them and held constant before the first
// and after the last; its integral from 0 is exact (piecewise quadratic), so a pose built from
// it has no step-size error.
class PiecewiseLinear {
public:
  PiecewiseLinear() = default;
  PiecewiseLinear(std::vector<double> t, std::vector<double> y);
  double value(double t) const;
  double integral(double t) const; // from 0 to t

private:
  double from_first(double t) const; // from t_0 to t
  std::vector<double> t_, y_, cum_;
  double at_zero_ = 0.0;
};

struct MotionTableRow {
  double time;   // s
  Vec3 velocity; // m/s of the axis origin
  double omega;  // rad/s about the axis
};

// Reads a table file: a header line "time, vx, vy, vz, omega" (that order), then one row per
// time in SI units (s, m/s, rad/s), times strictly increasing; '#' starts a comment. Throws
// InputError naming the file and line.
std::vector<MotionTableRow> read_motion_table(const std::string& path);

// The origin moves with the interpolated velocity and the body spins at the interpolated omega
// about `axis` through the (moving) origin: pose at t = rotation by ∫ω about the axis, origin
// displaced by ∫v, both integrals exact.
class TableMotion : public Motion {
public:
  TableMotion(const std::vector<MotionTableRow>& rows, const Vec3& axis, const Vec3& origin);
  std::string kind() const override { return "table"; }
  void advance(double t, double dt, const Load& load) override;
  void set_time(double t);

private:
  PiecewiseLinear v_[3], omega_;
  Vec3 axis_, origin_;
};

} // namespace pstac::mesh
