#include "cfd/fluid_layout.hpp"

#include "cfd/grid_loops.hpp"
#include "core/error.hpp"
#include "parallel/block_grid.hpp"
#include "parallel/partition.hpp"

#include <algorithm>
#include <cmath>

namespace pstac::cfd {

namespace {} // namespace

FluidLayout::FluidLayout(const FluidGrid& grid, const std::array<std::vector<int>, 3>& cuts,
                         const std::vector<int>& owner, MPI_Comm comm)
    : grid_(grid), comm_(comm), cuts_(cuts) {
  MPI_Comm_rank(comm, &rank_);
  for (int a = 0; a < 3; ++a) {
    const auto& c = cuts_[a];
    if (c.size() < 2 || c.front() != 0 || c.back() != grid.cells(a))
      throw RunError("fluid layout: the cuts along an axis must run from 0 to the cell count");
    for (std::size_t i = 1; i < c.size(); ++i)
      if (c[i] - c[i - 1] < std::max(1, grid.ghost(a)))
        throw RunError("fluid layout: a patch narrower than the ghost layers");
    np_[a] = static_cast<int>(c.size()) - 1;
  }
  if (static_cast<int>(owner.size()) != np_[0] * np_[1] * np_[2])
    throw RunError("fluid layout: one owner per patch expected");
  for (int pk = 0; pk < np_[2]; ++pk)
    for (int pj = 0; pj < np_[1]; ++pj)
      for (int pi = 0; pi < np_[0]; ++pi) {
        Patch p;
        p.cell = {pi, pj, pk};
        for (int a = 0; a < 3; ++a) {
          p.lo[a] = cuts_[a][p.cell[a]];
          p.n[a] = cuts_[a][p.cell[a] + 1] - p.lo[a];
        }
        p.owner = owner[patches_.size()];
        patches_.push_back(p);
      }
  std::int64_t count = 0;
  local_of_.assign(patches_.size(), -1);
  for (int p = 0; p < patch_count(); ++p)
    if (patches_[p].owner == rank_) {
      local_of_[p] = static_cast<int>(local_.size());
      local_.push_back(p);
      local_first_.push_back(count);
      const auto& n = patches_[p].n;
      count += static_cast<std::int64_t>(n[0]) * n[1] * n[2];
    }
  owned_ = count;
  MPI_Exscan(&count, &first_, 1, MPI_INT64_T, MPI_SUM, comm);
  if (rank_ == 0) first_ = 0;
  for (auto& f : local_first_) f += first_;
}

int FluidLayout::patch_along(int a, int i) const {
  const auto& c = cuts_[a];
  return static_cast<int>(std::upper_bound(c.begin(), c.end(), i) - c.begin()) - 1;
}

PatchArray FluidLayout::make_array(int k, Loc loc) const {
  const Patch& p = local_patch(k);
  std::array<int, 3> first{}, ext{};
  for (int a = 0; a < 3; ++a) {
    const int g = grid_.ghost(a);
    first[a] = p.lo[a] - g;
    ext[a] = p.n[a] + 2 * g + (face_axis(loc) == a ? 1 : 0);
  }
  return PatchArray(first, ext);
}

std::int64_t FluidLayout::cell_number(int k, int i, int j, int kk) const {
  const Patch& p = local_patch(k);
  return local_first_[k] + (i - p.lo[0]) +
         static_cast<std::int64_t>(p.n[0]) *
             ((j - p.lo[1]) + static_cast<std::int64_t>(p.n[1]) * (kk - p.lo[2]));
}

bool FluidLayout::on_boundary(int k, int a, bool high) const {
  if (grid_.periodic(a) || (grid_.dims() == 2 && a == 2)) return false;
  const Patch& p = local_patch(k);
  return high ? p.lo[a] + p.n[a] == grid_.cells(a) : p.lo[a] == 0;
}

PatchPlan plan_patches(const FluidGrid& grid, const parallel::BlockGrid& blocks,
                       const std::vector<int>& block_owner, int min_cells) {
  PatchPlan plan;
  for (int a = 0; a < 3; ++a) {
    const int n = grid.cells(a);
    const int nb = blocks.dims(a);
    std::vector<int>& c = plan.cuts[a];
    c.push_back(0);
    const double lo = comp(blocks.domain().lo, a), len = comp(blocks.domain().hi, a) - lo;
    for (int b = 1; b < nb; ++b) {
      // Nearest face to the block boundary, kept only when both sides keep min_cells cells.
      const double x = lo + len * b / nb;
      int best = 0;
      for (int i = 1; i <= n; ++i)
        if (std::fabs(grid.face(a, i) - x) < std::fabs(grid.face(a, best) - x)) best = i;
      if (best - c.back() >= min_cells && n - best >= min_cells) c.push_back(best);
    }
    c.push_back(n);
  }
  // Each patch goes to the owner of the block holding its centre.
  for (std::size_t pk = 0; pk + 1 < plan.cuts[2].size(); ++pk)
    for (std::size_t pj = 0; pj + 1 < plan.cuts[1].size(); ++pj)
      for (std::size_t pi = 0; pi + 1 < plan.cuts[0].size(); ++pi) {
        const std::size_t idx[3] = {pi, pj, pk};
        Vec3 x;
        for (int a = 0; a < 3; ++a) {
          const int i0 = plan.cuts[a][idx[a]], i1 = plan.cuts[a][idx[a] + 1];
          comp_ref(x, a) = 0.5 * (grid.face(a, i0) + grid.face(a, i1));
        }
        plan.owner.push_back(block_owner[blocks.block_of(x)]);
      }
  return plan;
}

PatchPlan standalone_patches(const FluidGrid& grid, int nranks, int min_cells) {
  // The block grid over the box in cell-index space (a cell is one unit long), so that blocks
  // are at least min_cells cells along every axis, whatever the grading and aspect ratio.
  dem::Domain index_box;
  for (int a = 0; a < 3; ++a) {
    comp_ref(index_box.hi, a) = grid.cells(a);
    index_box.periodic[a] = grid.periodic(a);
  }
  parallel::BlockGrid blocks;
  blocks.setup(index_box, min_cells);
  PatchPlan plan;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b <= blocks.dims(a); ++b)
      plan.cuts[a].push_back(
          static_cast<int>(std::lround(static_cast<double>(grid.cells(a)) * b / blocks.dims(a))));
  std::vector<double> work(blocks.count());
  for (int b = 0; b < blocks.count(); ++b) {
    const auto c = blocks.coords(b);
    work[b] = 1.0;
    for (int a = 0; a < 3; ++a) work[b] *= plan.cuts[a][c[a] + 1] - plan.cuts[a][c[a]];
  }
  plan.owner = parallel::partition_blocks(blocks, work, nranks);
  return plan;
}

} // namespace pstac::cfd
