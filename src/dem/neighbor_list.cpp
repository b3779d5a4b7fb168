#include "dem/neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace pstac::dem {

void CellGrid::setup(const Domain& domain, double min_cell) {
  domain_ = domain;
  const Vec3 L = domain.length();
  const double len[3] = {L.x, L.y, L.z};
  double inv[3];
  for (int a = 0; a < 3; ++a) {
    n_[a] = std::max(1, static_cast<int>(std::floor(len[a] / min_cell)));
    // Cap the grid so that huge empty domains do not allocate absurd cell arrays.
    n_[a] = std::min(n_[a], 1024);
    inv[a] = n_[a] / len[a];
  }
  inv_size_ = {inv[0], inv[1], inv[2]};
}

int CellGrid::cell_of(const Vec3& x) const {
  const Vec3 r = x - domain_.lo;
  int i[3] = {static_cast<int>(std::floor(r.x * inv_size_.x)),
              static_cast<int>(std::floor(r.y * inv_size_.y)),
              static_cast<int>(std::floor(r.z * inv_size_.z))};
  for (int a = 0; a < 3; ++a) {
    if (domain_.periodic[a])
      i[a] = ((i[a] % n_[a]) + n_[a]) % n_[a];
    else
      i[a] = std::clamp(i[a], 0, n_[a] - 1); // strays are removed by the solver
  }
  return i[0] + n_[0] * (i[1] + n_[1] * i[2]);
}

void CellGrid::bin(const std::vector<Vec3>& x) {
  const std::size_t n = x.size();
  cell_.resize(n);
  start_.assign(count() + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_[i] = cell_of(x[i]);
    ++start_[cell_[i] + 1];
  }
  for (int c = 0; c < count(); ++c) start_[c + 1] += start_[c];
  order_.resize(n);
  std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill[cell_[i]]++] = static_cast<std::int32_t>(i);
}

void NeighborList::build(const ParticleStore& p, std::size_t owned,
                         const std::vector<Vec3>& image) {
  const std::size_t n = p.size();
  offsets.assign(owned + 1, 0);
  neighbors.clear(); // keeps its capacity between builds
  reverse.clear();
  split.assign(owned, 0);
  ++builds;
  if (n == 0) return;
  xs_.resize(n);
  for (std::size_t i = 0; i < n; ++i) xs_[i] = image.empty() ? p.x[i] : p.x[i] + image[i];
  // The grid covers the local particles (owned and ghosts) only: ghosts already sit at their
  // periodic images, so it is never periodic itself.
  double rmax = 0.0;
  Domain box;
  box.lo = box.hi = xs_[0];
  for (std::size_t i = 0; i < n; ++i) {
    rmax = std::max(rmax, p.radius[i]);
    box.lo = {std::min(box.lo.x, xs_[i].x), std::min(box.lo.y, xs_[i].y),
              std::min(box.lo.z, xs_[i].z)};
    box.hi = {std::max(box.hi.x, xs_[i].x), std::max(box.hi.y, xs_[i].y),
              std::max(box.hi.z, xs_[i].z)};
  }
  const double cell = std::max(2.0 * rmax + skin, 1e-12);
  box.lo = box.lo - Vec3{cell, cell, cell};
  box.hi = box.hi + Vec3{cell, cell, cell};
  grid_.setup(box, cell);
  grid_.bin(xs_);

  const auto& start = grid_.start();
  const auto& order = grid_.order();
  const auto& cellix = grid_.cell_index();
  // Positions, radii and gids in cell order: a cell row (three cells along x) is one
  // contiguous range, read without the gather through `order`.
  sorted_x_.resize(n);
  sorted_r_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    sorted_x_[k] = xs_[order[k]];
    sorted_r_[k] = p.radius[order[k]];
  }
  const int nx = grid_.dims(0), ny = grid_.dims(1), nz = grid_.dims(2);
  entry_gid_.clear();
  for (std::size_t i = 0; i < owned; ++i) {
    offsets[i] = static_cast<std::int32_t>(neighbors.size());
    const Vec3 xi = xs_[i];
    const double ri = p.radius[i];
    const int c = cellix[i];
    const int cx = c % nx, cy = (c / nx) % ny, cz = c / (nx * ny);
    const int x0 = std::max(cx - 1, 0), x1 = std::min(cx + 1, nx - 1);
    row_.clear();
    for (int z = std::max(cz - 1, 0); z <= std::min(cz + 1, nz - 1); ++z)
      for (int y = std::max(cy - 1, 0); y <= std::min(cy + 1, ny - 1); ++y) {
        const int base = nx * (y + ny * z);
        for (std::int32_t k = start[base + x0]; k < start[base + x1 + 1]; ++k) {
          // (r_i + r_j) + skin: the same bits from either side, so (i, j) and (j, i) are
          // listed together and every owned pair has its reverse entry.
          const double cut = (ri + sorted_r_[k]) + skin;
          if (norm2(xi - sorted_x_[k]) >= cut * cut) continue;
          const std::int32_t j = order[k];
          if (j != static_cast<std::int32_t>(i)) row_.push_back({p.gid[j], j});
        }
      }
    std::sort(row_.begin(), row_.end(),
              [](const RowEntry& a, const RowEntry& b) { return a.gid < b.gid; });
    std::int32_t below = 0;
    for (const RowEntry& e : row_) {
      neighbors.push_back(e.index);
      entry_gid_.push_back(e.gid);
      below += e.gid < p.gid[i];
    }
    split[i] = offsets[i] + below;
  }
  offsets[owned] = static_cast<std::int32_t>(neighbors.size());
  // Rows ascend by gid: find each owned partner's entry for us by binary search.
  reverse.assign(neighbors.size(), -1);
  for (std::size_t i = 0; i < owned; ++i)
    for (std::int32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const std::int32_t j = neighbors[k];
      if (static_cast<std::size_t>(j) >= owned) continue;
      const auto first = entry_gid_.begin() + offsets[j],
                 last = entry_gid_.begin() + offsets[j + 1];
      const auto it = std::lower_bound(first, last, p.gid[i]);
      if (it != last && *it == p.gid[i])
        reverse[k] = static_cast<std::int32_t>(it - entry_gid_.begin());
    }
  eval.clear();
  eval_offsets.assign(owned + 1, 0);
  max_eval_row_ = 0;
  for (std::size_t i = 0; i < owned; ++i) {
    eval_offsets[i] = static_cast<std::int32_t>(eval.size());
    for (std::int32_t k = offsets[i]; k < offsets[i + 1]; ++k)
      if (k >= split[i] || static_cast<std::size_t>(neighbors[k]) >= owned || reverse[k] < 0)
        eval.push_back(k);
    max_eval_row_ =
        std::max(max_eval_row_, static_cast<std::int32_t>(eval.size()) - eval_offsets[i]);
  }
  eval_offsets[owned] = static_cast<std::int32_t>(eval.size());
}

} // namespace pstac::dem
