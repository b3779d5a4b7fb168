// The shared decomposition of a coupled run: the DEM's blocks are the fluid's patches.
#pragma once

#include "cfd/fluid_layout.hpp"
#include "core/config/config.hpp"
#include "dem/solver.hpp"

namespace pstac::coupling {

// Fixes the solver's blocks at two fluid cells (the ghost layers; never re-partitioned) and returns
// the patch plan with one patch per block, owned by the block's owner, so that particles and
// the fluid cells around them live on the same rank. CollectiveInputError where the grid
// and the particle domain differ (box, periodic sides) or where block boundaries cannot lie
// on cell faces (a graded grid, or cells of different widths along the axes), naming cfg's
// [grid] keys. Collective (the first rebuild).
cfd::PatchPlan shared_patches(const cfd::FluidGrid& grid, dem::Solver& solver,
                              const config::Config& cfg);

} // namespace pstac::coupling
