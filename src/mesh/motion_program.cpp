#include "mesh/motion_program.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

namespace pstac::mesh {

ProgramMotion::ProgramMotion(const Vec3& axis, const Vec3& origin)
    : ProgramMotion(axis, origin, axis) {}

ProgramMotion::ProgramMotion(const Vec3& axis, const Vec3& origin, const Vec3& travel)
    : axis_(unit_axis(axis, "program motion axis")), origin_(origin),
      travel_(unit_axis(travel, "program motion travel direction")) {
  set_time(0.0);
}

void ProgramMotion::append(const Segment& s) {
  if (!(s.end >= s.start) || !std::isfinite(s.end) || !std::isfinite(s.axial_speed) ||
      !std::isfinite(s.omega))
    throw InputError("program motion: a segment needs finite rates and end >= start");
  if (!segments_.empty() && s.start < segments_.back().end - 1e-15)
    throw InputError("program motion: a segment starts before the previous one ends");
  segments_.push_back(s);
}

double ProgramMotion::travel_at(double t) const {
  double z = 0.0;
  for (const Segment& s : segments_)
    z += s.axial_speed * std::clamp(t - s.start, 0.0, s.end - s.start);
  return z;
}

double ProgramMotion::angle_at(double t) const {
  double a = 0.0;
  for (const Segment& s : segments_) a += s.omega * std::clamp(t - s.start, 0.0, s.end - s.start);
  return a;
}

void ProgramMotion::set_time(double t) {
  const double angle = angle_at(t);
  pose_.rotation = angle != 0.0 ? rotation_from_axis_angle(axis_, angle) : Mat3{};
  pose_.pivot = origin_;
  pose_.position = origin_ + travel_ * travel_at(t);
  // The rates of the segment running at t (a half-open [start, end) interval).
  velocity_ = {};
  for (const Segment& s : segments_)
    if (t >= s.start && t < s.end) {
      velocity_.linear = travel_ * s.axial_speed;
      velocity_.omega = axis_ * s.omega;
    }
  velocity_.centre = pose_.position;
}

void ProgramMotion::advance(double t, double /*dt*/, const Load& /*load*/) {
  set_time(t);
}

} // namespace pstac::mesh
