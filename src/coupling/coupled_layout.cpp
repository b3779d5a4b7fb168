#include "coupling/coupled_layout.hpp"

#include "cfd/grid_loops.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace pstac::coupling {

namespace {
// Numbers in messages: six significant digits, no trailing zeros.
std::string num(double v) {
  return fmt::format("{:.6g}", v);
}
} // namespace

cfd::PatchPlan shared_patches(const cfd::FluidGrid& grid, dem::Solver& solver,
                              const config::Config& cfg) {
  const std::string where = cfg.where("grid", "lo");
  const dem::Domain& dom = solver.domain();
  double h = 1e300;
  for (int a = 0; a < 3; ++a) {
    const double lo = cfd::comp(dom.lo, a), hi = cfd::comp(dom.hi, a);
    const double tol = 1e-9 * (hi - lo);
    if (std::fabs(grid.lo(a) - lo) > tol || std::fabs(grid.hi(a) - hi) > tol)
      throw CollectiveInputError(where + ": the fluid box along " + std::string(1, "xyz"[a]) +
                                 " (" + num(grid.lo(a)) + " to " + num(grid.hi(a)) +
                                 " m) is not the [domain] box (" + num(lo) + " to " + num(hi) +
                                 " m)");
    if (grid.periodic(a) != dom.periodic[a])
      throw CollectiveInputError(where +
                                 ": the fluid's and the particles' periodic sides "
                                 "differ along " +
                                 std::string(1, "xyz"[a]));
    const double mean = (hi - lo) / grid.cells(a);
    for (int i = 0; i < grid.cells(a); ++i)
      if (std::fabs(grid.width(a, i) - mean) > 1e-6 * mean)
        throw CollectiveInputError(cfg.where("grid", std::string("grading_") + "xyz"[a]) +
                                   ": coupled runs need a uniform fluid grid (axis " +
                                   std::string(1, "xyz"[a]) + " is graded)");
    h = std::min(h, mean);
  }
  // Blocks as many (narrowest) cells wide as the fluid's ghost layers (a patch holds at least
  // that many cells), or as wide as the neighbour cut-off needs.
  const int cells_per_block = std::max(1, std::max({grid.ghost(0), grid.ghost(1), grid.ghost(2)}));
  solver.fix_blocks(cells_per_block * h * (1.0 - 1e-9));
  const parallel::BlockGrid& blocks = solver.blocks();
  for (int a = 0; a < 3; ++a) {
    const double lo = cfd::comp(dom.lo, a), len = cfd::comp(dom.hi, a) - lo;
    const int nb = blocks.dims(a);
    for (int b = 1; b < nb; ++b) {
      const double x = lo + len * b / nb;
      const double cells = (x - grid.lo(a)) / grid.width(a, 0);
      if (std::fabs(cells - std::round(cells)) > 1e-6)
        throw CollectiveInputError(
            where + ": the particles' blocks (" + num(nb) + " along " + std::string(1, "xyz"[a]) +
            ") do not fall on the fluid's cell faces (" + num(grid.cells(a)) +
            " cells): give the axes (nearly) the same cell width, with even cell counts (blocks "
            "are "
            "two cells wide)");
    }
  }
  return cfd::plan_patches(grid, blocks, solver.block_owner(), 1);
}

} // namespace pstac::coupling
