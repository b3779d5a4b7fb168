#include "cfd/immersed_body.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pstac::cfd {

void ImmersedBody::take_reference() {
  reference_centre = centre;
  reference.resize(offsets.size());
  for (std::size_t l = 0; l < offsets.size(); ++l) reference[l] = centre + offsets[l];
}

void ImmersedBody::place_at(const mesh::Pose& pose, const mesh::RigidVelocity& rate) {
  centre = pose.apply(reference_centre);
  for (std::size_t l = 0; l < offsets.size(); ++l) offsets[l] = pose.apply(reference[l]) - centre;
  velocity = rate.at(centre);
  angular_velocity = rate.omega;
}

void ImmersedBody::set_motion(std::shared_ptr<mesh::Motion> m) {
  motion = std::move(m);
  if (!motion) return;
  take_reference();
  place_at(motion->pose(), motion->velocity());
}

void ImmersedBody::advance(double dt, const mesh::Load& load) {
  time += dt;
  if (!motion) return;             // a body built without a motion stays where it is
  motion->advance(time, dt, load); // prescribed motions do not read the load
  place_at(motion->pose(), motion->velocity());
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

namespace {

// Halves the triangle across its longest edge until no edge is longer than `spacing`, and puts
// a marker at each piece's centroid: long thin triangles are cut along their length only.
void sample_triangle(const Vec3& a, const Vec3& b, const Vec3& c, double spacing, double cell_width,
                     const Vec3& centre, ImmersedBody& body) {
  const double ab = dot(b - a, b - a), bc = dot(c - b, c - b), ca = dot(a - c, a - c);
  const double longest = std::max({ab, bc, ca});
  if (longest <= spacing * spacing) {
    body.offsets.push_back((a + b + c) * (1.0 / 3.0) - centre);
    body.volume.push_back(0.5 * std::sqrt(dot(cross(b - a, c - a), cross(b - a, c - a))) *
                          cell_width);
    return;
  }
  if (longest == ab) {
    const Vec3 m = (a + b) * 0.5;
    sample_triangle(a, m, c, spacing, cell_width, centre, body);
    sample_triangle(m, b, c, spacing, cell_width, centre, body);
  } else if (longest == bc) {
    const Vec3 m = (b + c) * 0.5;
    sample_triangle(a, b, m, spacing, cell_width, centre, body);
    sample_triangle(a, m, c, spacing, cell_width, centre, body);
  } else {
    const Vec3 m = (c + a) * 0.5;
    sample_triangle(a, b, m, spacing, cell_width, centre, body);
    sample_triangle(m, b, c, spacing, cell_width, centre, body);
  }
}

} // namespace

ImmersedBody surface_body(const std::string& name, const std::vector<Vec3>& vertices,
                          const std::vector<std::array<int, 3>>& triangles, const Vec3& centre,
                          double spacing, double cell_width) {
  ImmersedBody b;
  b.name = name;
  b.centre = centre;
  for (const auto& t : triangles)
    sample_triangle(vertices[t[0]], vertices[t[1]], vertices[t[2]], spacing, cell_width, centre, b);
  return b;
}

ImmersedBody section_body(const std::string& name, const std::vector<Vec3>& vertices,
                          const std::vector<std::array<int, 3>>& triangles, double z,
                          const Vec3& centre, double spacing, double cell_width, double thickness) {
  ImmersedBody b;
  b.name = name;
  b.centre = centre;
  for (const auto& t : triangles) {
    // Where the triangle's edges cross the plane: none or two points (a corner on the plane
    // counts once for each edge that has it as an end below and one above).
    std::vector<Vec3> cut;
    for (int e = 0; e < 3; ++e) {
      const Vec3 p = vertices[t[e]], q = vertices[t[(e + 1) % 3]];
      const bool below_p = p.z < z, below_q = q.z < z;
      if (below_p == below_q) continue;
      cut.push_back(p + (q - p) * ((z - p.z) / (q.z - p.z)));
    }
    if (cut.size() != 2) continue;
    const Vec3 d = cut[1] - cut[0];
    const double len = std::sqrt(dot(d, d));
    if (len == 0.0) continue;
    const int n = std::max(1, static_cast<int>(std::ceil(len / spacing)));
    for (int i = 0; i < n; ++i) {
      b.offsets.push_back(cut[0] + d * ((i + 0.5) / n) - centre);
      b.volume.push_back(len / n * thickness * cell_width);
    }
  }
  return b;
}

} // namespace pstac::cfd
