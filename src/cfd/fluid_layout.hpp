// FluidLayout: the fluid grid cut into patches (the blocks that own particles), owned by ranks.
#pragma once

#include "cfd/fluid_grid.hpp"
#include "cfd/patch_array.hpp"

#include <array>
#include <cstdint>
#include <mpi.h>
#include <vector>

namespace pstac::parallel {
class BlockGrid;
}

namespace pstac::cfd {

struct Patch {
  std::array<int, 3> lo;   // first cell (global index)
  std::array<int, 3> n;    // cells per axis
  std::array<int, 3> cell; // the patch's coordinates in the patch grid
  int owner = 0;           // rank
};

// Patches form a tensor-product grid of cell ranges (the block grid's boxes, snapped to cell
// faces); any rank may own any set of them. This rank's owned cells are numbered
// contiguously (patch by patch, x fastest): the pressure matrix's rows in that ownership.
class FluidLayout {
public:
  // cuts[a]: increasing cell indices 0 = c_0 < c_1 < ... < c_m = cells(a), one patch per
  // interval; owner: rank of each patch, x fastest over the patch grid.
  FluidLayout(const FluidGrid& grid, const std::array<std::vector<int>, 3>& cuts,
              const std::vector<int>& owner, MPI_Comm comm);

  const FluidGrid& grid() const { return grid_; }
  MPI_Comm comm() const { return comm_; }
  int rank() const { return rank_; }
  int patch_count() const { return static_cast<int>(patches_.size()); }
  const Patch& patch(int p) const { return patches_[p]; }
  // The patches this rank owns, in numbering order.
  const std::vector<int>& local() const { return local_; }
  const Patch& local_patch(int k) const { return patches_[local_[k]]; }
  // Local index of patch p (-1 where another rank owns it).
  int local_of(int p) const { return local_of_[p]; }

  // Index of the patch owning cell index i along axis a (i in [0, cells(a))).
  int patch_along(int a, int i) const;
  int patch_index(const std::array<int, 3>& pc) const {
    return pc[0] + np_[0] * (pc[1] + np_[1] * pc[2]);
  }

  // The storage box of a field at `loc` on local patch k: the patch's cells and ghosts, plus
  // the one extra face on the face axis.
  PatchArray make_array(int k, Loc loc) const;

  // Owned cells on this rank and the global number of its first one.
  std::int64_t owned_cells() const { return owned_; }
  std::int64_t first_cell() const { return first_; }
  // Global number of local patch k's cell (i, j, k) (global indices inside the patch).
  std::int64_t cell_number(int k, int i, int j, int kk) const;

  // Whether local patch k touches the domain side (axis a, high or low) that is not periodic.
  bool on_boundary(int k, int a, bool high) const;

private:
  const FluidGrid& grid_;
  MPI_Comm comm_;
  int rank_ = 0;
  int np_[3] = {1, 1, 1};
  std::array<std::vector<int>, 3> cuts_;
  std::vector<Patch> patches_;
  std::vector<int> local_;
  std::vector<int> local_of_;             // per patch: its index in local_, or -1
  std::vector<std::int64_t> local_first_; // number of each local patch's first cell
  std::int64_t owned_ = 0, first_ = 0;
};

// Cuts and owners from a block grid over the fluid box and its partition: each block's
// boundaries snapped to the nearest cell face (at least `min_cells` cells per patch).
struct PatchPlan {
  std::array<std::vector<int>, 3> cuts;
  std::vector<int> owner;
};
PatchPlan plan_patches(const FluidGrid& grid, const parallel::BlockGrid& blocks,
                       const std::vector<int>& block_owner, int min_cells);

// Patches of a fluid-only run over `nranks` ranks: a block grid over the fluid box with blocks
// about `min_cells` cells wide, partitioned (parallel::partition_blocks) by cell count.
PatchPlan standalone_patches(const FluidGrid& grid, int nranks, int min_cells);

} // namespace pstac::cfd
