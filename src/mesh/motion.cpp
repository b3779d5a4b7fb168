#include "mesh/motion.hpp"

#include "core/error.hpp"

#include <cmath>

namespace pstac::mesh {

Vec3 unit_axis(const Vec3& v, const std::string& what) {
  const double len = norm(v);
  if (!std::isfinite(len) || !(len > 0.0))
    throw InputError(what + " must be a finite, non-zero vector");
  return v / len;
}

ConstantMotion::ConstantMotion(const Vec3& velocity, const Vec3& axis, double omega,
                               const Vec3& origin, std::string kind)
    : v_(velocity), axis_(unit_axis(axis, "motion axis")), origin_(origin), omega_(omega),
      moves_(omega != 0.0 || norm2(velocity) > 0.0), kind_(std::move(kind)) {
  if (!std::isfinite(omega) || !std::isfinite(norm2(velocity)) || !std::isfinite(norm2(origin)))
    throw InputError("motion: velocity, omega and origin must be finite");
  set_time(0.0);
}

void ConstantMotion::set_time(double t) {
  pose_.rotation = omega_ != 0.0 ? rotation_from_axis_angle(axis_, omega_ * t) : Mat3{};
  pose_.pivot = origin_;
  pose_.position = origin_ + v_ * t;
  velocity_.linear = v_;
  velocity_.omega = axis_ * omega_;
  velocity_.centre = pose_.position;
}

void ConstantMotion::advance(double t, double /*dt*/, const Load& /*load*/) {
  set_time(t);
}

ConstantMotion fixed_motion() {
  return ConstantMotion({}, {0.0, 0.0, 1.0}, 0.0, {}, "fixed");
}

HelicalRates helical_rates(double tip_speed, double blade_radius, double helix_angle) {
  if (!(blade_radius > 0.0) || !std::isfinite(blade_radius))
    throw InputError("helical motion needs blade_radius > 0");
  if (!std::isfinite(tip_speed) || !std::isfinite(helix_angle))
    throw InputError("helical motion needs a finite tip_speed and helix_angle");
  return {tip_speed * std::cos(helix_angle) / blade_radius,
          std::fabs(tip_speed) * std::sin(helix_angle)};
}

ConstantMotion helical_motion(double tip_speed, double blade_radius, double helix_angle,
                              const Vec3& axis, const Vec3& origin) {
  const HelicalRates r = helical_rates(tip_speed, blade_radius, helix_angle);
  const Vec3 a = unit_axis(axis, "helical motion axis");
  return ConstantMotion(a * r.axial_speed, a, r.omega, origin, "helical");
}

ConstantMotion roller_motion(double speed, const Vec3& direction, const Vec3& axis, double omega,
                             const Vec3& origin) {
  const Vec3 d = unit_axis(direction, "roller direction");
  return ConstantMotion(d * speed, axis, omega, origin, "roller");
}

} // namespace pstac::mesh
