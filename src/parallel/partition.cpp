#include "parallel/partition.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#ifdef PSTAC_HAVE_METIS
#include <metis.h>
#endif

namespace pstac::parallel {

namespace {

void bisect(const BlockGrid& grid, const std::vector<double>& work, std::vector<int> blocks,
            int first_part, int nparts, std::vector<int>& owner) {
  if (nparts == 1) {
    for (int b : blocks) owner[b] = first_part;
    return;
  }
  // Cut along the axis along which these blocks spread widest, at the work fraction that
  // gives each side its share of parts.
  int lo[3] = {1 << 30, 1 << 30, 1 << 30}, hi[3] = {-1, -1, -1};
  for (int b : blocks) {
    const auto c = grid.coords(b);
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], c[a]);
      hi[a] = std::max(hi[a], c[a]);
    }
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
    if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
  std::stable_sort(blocks.begin(), blocks.end(), [&](int a, int b) {
    const auto ca = grid.coords(a), cb = grid.coords(b);
    if (ca[axis] != cb[axis]) return ca[axis] < cb[axis];
    return a < b;
  });
  const int left_parts = nparts / 2;
  double total = 0.0;
  for (int b : blocks) total += work[b];
  const double target = total * left_parts / nparts;
  // Split between whole blocks, closest to the target, leaving at least one block per part.
  std::size_t cut = 0;
  double acc = 0.0, best = 1e300;
  std::size_t best_cut = left_parts;
  for (cut = 0; cut < blocks.size(); ++cut) {
    if (cut >= static_cast<std::size_t>(left_parts) &&
        blocks.size() - cut >= static_cast<std::size_t>(nparts - left_parts)) {
      const double miss = std::abs(acc - target);
      if (miss < best) {
        best = miss;
        best_cut = cut;
      }
    }
    acc += work[blocks[cut]];
  }
  std::vector<int> left(blocks.begin(), blocks.begin() + best_cut);
  std::vector<int> right(blocks.begin() + best_cut, blocks.end());
  bisect(grid, work, std::move(left), first_part, left_parts, owner);
  bisect(grid, work, std::move(right), first_part + left_parts, nparts - left_parts, owner);
}

} // namespace

std::vector<int> bisect_blocks(const BlockGrid& grid, const std::vector<double>& work, int nparts) {
  std::vector<int> owner(grid.count(), 0);
  std::vector<int> all(grid.count());
  std::iota(all.begin(), all.end(), 0);
  bisect(grid, work, std::move(all), 0, nparts, owner);
  return owner;
}

std::vector<int> partition_blocks(const BlockGrid& grid, const std::vector<double>& work,
                                  int nparts) {
  const int nb = grid.count();
  if (nparts > nb)
    throw InputError("the domain holds only " + std::to_string(nb) +
                     " blocks of at least one neighbour cut-off for " + std::to_string(nparts) +
                     " ranks: use fewer ranks or a larger domain");
  if (nparts == 1) return std::vector<int>(nb, 0);
#ifdef PSTAC_HAVE_METIS
  // Integer vertex weights for METIS: work scaled so that the largest block weighs 1e6.
  const double wmax = *std::max_element(work.begin(), work.end());
  std::vector<idx_t> xadj(nb + 1, 0), adjncy, vwgt(nb);
  for (int b = 0; b < nb; ++b) {
    vwgt[b] = std::max<idx_t>(1, static_cast<idx_t>(std::llround(1e6 * work[b] / wmax)));
    std::vector<int> seen;
    for (const BlockNeighbor& n : grid.neighbors(b))
      if (n.block != b && std::find(seen.begin(), seen.end(), n.block) == seen.end()) {
        seen.push_back(n.block);
        adjncy.push_back(n.block);
      }
    xadj[b + 1] = static_cast<idx_t>(adjncy.size());
  }
  idx_t nvtxs = nb, ncon = 1, np = nparts, objval = 0;
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_SEED] = 7;     // same input, same partition, on every rank
  options[METIS_OPTION_UFACTOR] = 10; // allow 1 % imbalance
  std::vector<idx_t> part(nb, 0);
  const int status =
      METIS_PartGraphKway(&nvtxs, &ncon, xadj.data(), adjncy.data(), vwgt.data(), nullptr, nullptr,
                          &np, nullptr, nullptr, options, &objval, part.data());
  if (status != METIS_OK) return bisect_blocks(grid, work, nparts);
  std::vector<int> owner(part.begin(), part.end());
  // METIS may leave a part empty on tiny graphs; bisection never does.
  std::vector<int> used(nparts, 0);
  for (int o : owner) used[o] = 1;
  if (std::find(used.begin(), used.end(), 0) != used.end())
    return bisect_blocks(grid, work, nparts);
  return owner;
#else
  return bisect_blocks(grid, work, nparts);
#endif
}

double imbalance(const std::vector<int>& owner, const std::vector<double>& work, int nparts) {
  std::vector<double> per(nparts, 0.0);
  for (std::size_t b = 0; b < owner.size(); ++b) per[owner[b]] += work[b];
  const double total = std::accumulate(per.begin(), per.end(), 0.0);
  if (total <= 0.0) return 1.0;
  return *std::max_element(per.begin(), per.end()) / (total / nparts);
}

std::string partition_method() {
#ifdef PSTAC_HAVE_METIS
  return "metis";
#else
  return "bisection";
#endif
}

} // namespace pstac::parallel
