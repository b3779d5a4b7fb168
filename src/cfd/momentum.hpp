// The explicit momentum step of the projection method: the tentative velocity F.
#pragma once

#include "cfd/boundary.hpp"

namespace pstac::cfd {

struct MomentumParams {
  double nu = 1e-6;    // kinematic viscosity, m^2/s
  Vec3 acceleration;   // body force per mass (gravity), m/s^2
  double upwind = 0.0; // share of first-order upwinding blended into central convection
  // A body force per mass on the faces (the particles' reaction in a coupled run, m/s^2),
  // added like `acceleration`; null: none.
  const VelocityParts* body_force = nullptr;
};

// F = u + dt (nu lap u - div(u u) + g + b) on every owned face that is not a boundary face, in
// finite-volume form on the graded grid (the control volume of face i spans the centres of
// cells i-1 and i); boundary faces get F = u, outflow faces F of the face inside. Needs u's
// ghosts filled (halo, then boundary conditions).
//
// Time scheme: with `rate` null, forward Euler. Otherwise Adams-Bashforth 2 with variable steps:
// `rate` holds the previous step's d(u)/dt on entry (prev_dt > 0; with prev_dt = 0 this step
// is Euler) and this step's on return, F = u + dt ((1 + r/2) R(n) - (r/2) R(n-1)), r = dt /
// prev_dt. AB2 lifts forward Euler's limit dt < 2 nu / |u|^2 of central convection, so that
// the advective CFL number sets the step.
void tentative_velocity(const FluidLayout& layout, const Boundaries& bc, const MomentumParams& mp,
                        double dt, const VelocityParts& u, VelocityParts& f,
                        VelocityParts* rate = nullptr, double prev_dt = 0.0);

// Loops over the faces of component c that local patch k updates (owned, not on a boundary).
template <class F> void for_interior_faces(const FluidLayout& layout, int k, int c, F&& fn) {
  const FluidGrid& g = layout.grid();
  const Patch& p = layout.local_patch(k);
  std::array<int, 3> lo = p.lo, hi{};
  for (int a = 0; a < 3; ++a) hi[a] = p.lo[a] + p.n[a];
  if (!g.periodic(c) && lo[c] == 0) lo[c] = 1;
  std::array<int, 3> x{};
  for (x[2] = lo[2]; x[2] < hi[2]; ++x[2])
    for (x[1] = lo[1]; x[1] < hi[1]; ++x[1])
      for (x[0] = lo[0]; x[0] < hi[0]; ++x[0]) fn(x);
}

} // namespace pstac::cfd
