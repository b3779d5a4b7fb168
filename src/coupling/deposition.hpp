// Particle quantities spread onto the fluid's cell centres by a cloud-in-cell kernel.
#pragma once

#include "cfd/fluid_halo.hpp"
#include "cfd/fluid_layout.hpp"
#include "core/vec3.hpp"

#include <array>
#include <vector>

namespace pstac::coupling {

// The tent's elements and weights around a point, per axis, in one local patch array (the
// patch holding its cell, or the nearest): the same for every field at the same Loc, so a
// caller spreading or reading several such fields at one point computes it once.
struct AxisWeights {
  int first = 0, count = 0;
  double w[2] = {0.0, 0.0};
};
struct Footprint {
  int k = -1; // local patch
  std::array<AxisWeights, 3> aw;
};
// RunError if x lies too far outside this rank's patches for `parts`' ghosts (any field at
// `loc`) to hold the footprint.
Footprint footprint(const cfd::FluidLayout& layout, const std::vector<cfd::PatchArray>& parts,
                    const Vec3& x, cfd::Loc loc);
void deposit(const Footprint& fp, std::vector<cfd::PatchArray>& parts, double amount);
double gather(const Footprint& fp, const std::vector<cfd::PatchArray>& parts);

// Adds `amount` at point x to the cell-centred field `parts` (one array per local patch, made
// by layout.make_array(k, Loc::Centre)): per axis a tent one local cell width wide around x
// (cloud in cell: the two nearest centres share it linearly), the weights renormalised where
// a non-periodic side cuts the tent off, so the amount is conserved. The footprint may fall on
// ghosts: FluidHalo::accumulate() then hands it to the owners. x is deposited through the
// local patch holding its cell, or the nearest one (a particle's block boundary and the
// patch's, snapped to cell faces, differ by less than a cell); RunError if x lies too far
// outside this rank's patches for their ghosts to hold the footprint.
// With `loc` a face field (made with that Loc), the tent along the face axis spans the two
// faces of x's cell, the other axes as at centres.
void deposit(const cfd::FluidLayout& layout, std::vector<cfd::PatchArray>& parts, const Vec3& x,
             double amount, cfd::Loc loc = cfd::Loc::Centre);

// The transpose of deposit: the field at x weighted by the same tent (ghosts must be filled),
// e.g. the fluid velocity or fluid fraction a particle sees. Linear interpolation away from
// non-periodic sides; at them the share of the missing centre goes to the one inside.
double gather(const cfd::FluidLayout& layout, const std::vector<cfd::PatchArray>& parts,
              const Vec3& x, cfd::Loc loc = cfd::Loc::Centre);

// The solid volume fraction of the cells: each particle's volume deposited, the ghosts
// accumulated, divided by the cell volume. `x` and `volume`: this rank's particles.
// Collective.
std::vector<cfd::PatchArray> solid_fraction(const cfd::FluidLayout& layout,
                                            const cfd::FluidHalo& centre_halo,
                                            const std::vector<Vec3>& x,
                                            const std::vector<double>& volume);

} // namespace pstac::coupling
