#include "cfd/immersed_body.hpp"

#include <cmath>
#include <numbers>

namespace pstac::cfd {

void ImmersedBody::advance(double dt) {
  centre += velocity * dt;
  const double w = std::sqrt(dot(angular_velocity, angular_velocity));
  if (w * dt == 0.0) return;
  // Rodrigues' rotation of every offset by angle w dt about the unit axis.
  const Vec3 k = angular_velocity * (1.0 / w);
  const double c = std::cos(w * dt), s = std::sin(w * dt);
  for (Vec3& o : offsets) o = o * c + cross(k, o) * s + k * (dot(k, o) * (1.0 - c));
  if (std::fabs(k.z) > 0.0) rotation += w * dt * k.z;
}

ImmersedBody cylinder_body(const std::string& name, const Vec3& centre, double radius,
                           double length, int rings, double spacing, double cell_width) {
  ImmersedBody b;
  b.name = name;
  b.centre = centre;
  const double circumference = 2.0 * std::numbers::pi * radius;
  const int around = std::max(8, static_cast<int>(std::lround(circumference / spacing)));
  const double arc = circumference / around;
  const double dz = length / rings;
  for (int r = 0; r < rings; ++r)
    for (int i = 0; i < around; ++i) {
      const double t = 2.0 * std::numbers::pi * i / around;
      b.offsets.push_back(
          {radius * std::cos(t), radius * std::sin(t), (r + 0.5) * dz - 0.5 * length});
      b.volume.push_back(arc * cell_width * dz);
    }
  return b;
}

ImmersedBody sphere_body(const std::string& name, const Vec3& centre, double radius, double spacing,
                         double cell_width) {
  ImmersedBody b;
  b.name = name;
  b.centre = centre;
  const double area = 4.0 * std::numbers::pi * radius * radius;
  const int n = std::max(12, static_cast<int>(std::lround(area / (spacing * spacing))));
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double rxy = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double t = golden * i;
    b.offsets.push_back({radius * rxy * std::cos(t), radius * rxy * std::sin(t), radius * z});
    b.volume.push_back(area / n * cell_width);
  }
  return b;
}

} // namespace pstac::cfd
