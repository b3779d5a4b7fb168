// Boundary conditions of the fluid domain's six sides, and the ghost values they imply.
#pragma once

#include "cfd/fluid_layout.hpp"
#include "core/vec3.hpp"

#include <array>
#include <string>
#include <vector>

namespace pstac::cfd {

enum class SideKind { Wall, Inflow, Outflow, Symmetry, Periodic };
enum class Profile { Uniform, Parabolic };

// One side: a wall moving at `velocity` (tangential part; a normal part would be a porous wall),
// an inflow of `velocity` (uniform, or parabolic across the side with `velocity` its peak), an
// outflow (zero normal gradient, pressure 0), a symmetry plane (free slip), or periodic.
struct Side {
  SideKind kind = SideKind::Wall;
  Vec3 velocity;
  Profile profile = Profile::Uniform;
};

struct Boundaries {
  std::array<std::array<Side, 2>, 3> side; // [axis][0 low, 1 high]
  // Whether some side fixes the pressure (else it is defined up to a constant).
  bool any_outflow(int dims) const;
};

SideKind side_kind_from_name(const std::string& name);
const char* side_kind_name(SideKind kind);

using VelocityParts = std::array<std::vector<PatchArray>, 3>;

// The prescribed velocity component c at point x of side (a, high): a wall's or an inflow's
// (with its profile); 0 for symmetry and outflow.
double side_velocity(const FluidGrid& grid, const Side& side, int a, int c, double x_b, double x_c);

// Sets the normal velocity on the boundary faces (all but outflow faces, which the projection
// sets) and fills the velocity ghosts outside the domain: tangential ghosts mirror the wall
// value, normal ghosts extrapolate linearly through the boundary face. With the fluid fraction
// on the faces (a volume-averaged fluid, u interstitial) a prescribed normal velocity is
// superficial: the face gets it divided by the face's fluid fraction, so that the flux through
// the side is the one given whatever the particles next to it.
void apply_velocity_bc(const FluidLayout& layout, const Boundaries& bc, VelocityParts& u,
                       const VelocityParts* eps_face = nullptr);

// Pressure ghosts outside the domain: zero gradient, or p = 0 on an outflow side.
void apply_pressure_bc(const FluidLayout& layout, const Boundaries& bc, std::vector<PatchArray>& p);

} // namespace pstac::cfd
