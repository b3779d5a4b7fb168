// ImmersedBody: a rigid body seen by the fluid as Lagrangian markers on its surface.
#pragma once

#include "core/vec3.hpp"
#include "mesh/motion.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace pstac::cfd {

// Markers at rest positions relative to the body's reference point, each with the fluid
// volume it forces (surface element times one cell width); the body moves rigidly by a
// mesh::Motion (pstac's mesh motions), a force-controlled one driven by the fluid's load.
// Without one it stays where it is, and its velocity and angular velocity are only what the
// forcing imposes on the surface.
struct ImmersedBody {
  std::string name;
  std::vector<Vec3> offsets; // marker positions minus `centre`
  std::vector<double> volume;
  Vec3 centre, velocity, angular_velocity; // velocity: of the centre
  // The motion and the pose it moves: the markers and the centre where the motion's time 0
  // has them. Shared: bodies are copied, the motion's state is one.
  std::shared_ptr<mesh::Motion> motion;
  std::vector<Vec3> reference;
  Vec3 reference_centre;
  double time = 0.0;

  // Puts the body under `m` (null: none) from its current position, taken as the motion's
  // time-0 pose; velocity and angular velocity become the motion's.
  void set_motion(std::shared_ptr<mesh::Motion> m);

  std::size_t markers() const { return offsets.size(); }
  Vec3 position(std::size_t l) const { return centre + offsets[l]; }
  Vec3 marker_velocity(std::size_t l) const {
    return velocity + cross(angular_velocity, offsets[l]);
  }
  // Over dt: the markers, centre and rates at the motion's pose of the new time; `load` (the
  // fluid's, in N and N m) drives a force-controlled motion.
  void advance(double dt, const mesh::Load& load = {});

  // A body moved by someone else (a DEM mesh's motion in a coupled run): take the current
  // markers and centre as the reference pose, then place_at() puts them at the pose of that
  // reference and gives them its rates.
  void take_reference();
  void place_at(const mesh::Pose& pose, const mesh::RigidVelocity& rate);
};

// A circular cylinder along z through `centre` (radius r) spanning `length` in z: rings of
// markers about `spacing` apart around the circumference (one ring in 2D, where `length` is
// the box thickness). Each marker forces arc x spacing_normal x its share of the length.
ImmersedBody cylinder_body(const std::string& name, const Vec3& centre, double radius,
                           double length, int rings, double spacing, double cell_width);

// A sphere: markers about `spacing` apart (a Fibonacci lattice), each forcing its share of
// the area times one cell width.
ImmersedBody sphere_body(const std::string& name, const Vec3& centre, double radius, double spacing,
                         double cell_width);

// A triangulated surface (an STL's triangles, vertex positions absolute): each triangle halved
// across its longest edge until no edge is longer than `spacing`, one marker at each piece's
// centroid forcing its area times one cell width. `centre` is the
// reference point of the body's motion and torque.
ImmersedBody surface_body(const std::string& name, const std::vector<Vec3>& vertices,
                          const std::vector<std::array<int, 3>>& triangles, const Vec3& centre,
                          double spacing, double cell_width);

// The 2D counterpart: the surface cut by the plane z = `z` (the outline of an extruded STL),
// each piece of the outline split into steps of at most `spacing`, one marker at each step's
// middle forcing its length times `thickness` (the box's) times one cell width.
ImmersedBody section_body(const std::string& name, const std::vector<Vec3>& vertices,
                          const std::vector<std::array<int, 3>>& triangles, double z,
                          const Vec3& centre, double spacing, double cell_width, double thickness);

} // namespace pstac::cfd
