// Cell-binned Verlet neighbour list with a skin (full list of the owned particles' rows).
#pragma once

#include "dem/domain.hpp"
#include "dem/particles.hpp"

#include <cstdint>
#include <vector>

namespace pstac::dem {

// Uniform grid of cubic-ish cells covering the domain, each at least `min_cell` wide.
class CellGrid {
public:
  void setup(const Domain& domain, double min_cell);
  int cell_of(const Vec3& x) const;
  int dims(int axis) const { return n_[axis]; }
  int count() const { return n_[0] * n_[1] * n_[2]; }
  // Bins particles: after this, particles of cell c are order[start[c] .. start[c+1]).
  void bin(const std::vector<Vec3>& x);
  const std::vector<std::int32_t>& start() const { return start_; }
  const std::vector<std::int32_t>& order() const { return order_; }
  const std::vector<std::int32_t>& cell_index() const { return cell_; }

private:
  Domain domain_;
  int n_[3] = {1, 1, 1};
  Vec3 inv_size_;
  std::vector<std::int32_t> start_, order_, cell_;
};

// Full Verlet list for the owned particles of a rank: row i (i < owned) lists every local
// particle j (owned or ghost, j != i) with |x_i - x_j| < r_i + r_j + skin, ordered by global
// id. Positions are x + image (ghosts keep their owner's bits in x and their periodic shift
// in image), so rows need no image codes and the grid is never periodic.
class NeighborList {
public:
  // Rebuild when any particle moved more than half the skin since the last build
  // (displacement mode) or every `interval` steps (interval mode, as in the thesis).
  enum class Mode { Displacement, Interval };

  double skin = 0.0;
  Mode mode = Mode::Displacement;
  long interval = 100;

  // Rows for particles [0, owned) of p, candidates among all of p. `image` has one shift
  // per particle of p (empty: none).
  void build(const ParticleStore& p, std::size_t owned, const std::vector<Vec3>& image = {});

  // CSR layout: neighbours of i are neighbors[offsets[i] .. offsets[i+1]).
  std::vector<std::int32_t> offsets;
  std::vector<std::int32_t> neighbors;
  // For entry k = (i, j) with j owned: the entry (j, i) of row j; -1 when j is a ghost.
  std::vector<std::int32_t> reverse;
  // First entry of row i whose partner has a higher global id than i (rows ascend by gid).
  std::vector<std::int32_t> split;
  // The entries a rank evaluates (a pair once, from its lower-gid side): of row i, those
  // with a higher-gid partner, and those whose lower-gid partner is a ghost (its owner is
  // elsewhere or it is a periodic image). eval[eval_offsets[i] .. eval_offsets[i+1]).
  std::vector<std::int32_t> eval, eval_offsets;
  long builds = 0;

  std::size_t entry_count() const { return neighbors.size(); }
  // The longest row of `eval` (what a force loop's per-row scratch must hold).
  std::int32_t max_eval_row() const { return max_eval_row_; }
  std::size_t rows() const { return offsets.empty() ? 0 : offsets.size() - 1; }

private:
  std::int32_t max_eval_row_ = 0;
  CellGrid grid_;
  std::vector<Vec3> xs_, sorted_x_;
  std::vector<double> sorted_r_;
  struct RowEntry {
    std::int64_t gid;
    std::int32_t index;
  };
  std::vector<RowEntry> row_;
  std::vector<std::int64_t> entry_gid_; // gid of each entry's partner
};

} // namespace pstac::dem
