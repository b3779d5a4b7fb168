#include "coupling/deposition.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pstac::coupling {

using cfd::FluidGrid;
using cfd::FluidLayout;
using cfd::Loc;
using cfd::PatchArray;

namespace {

// The tent's cells and weights along one axis (AxisWeights): at most two centres (the kernel is
// one cell wide), none outside a non-periodic side.
AxisWeights axis_weights(const FluidGrid& g, int a, double x, Loc loc) {
  AxisWeights aw;
  if (a >= g.dims()) { // the one cell of a 2D grid's z axis
    aw.count = 1;
    aw.w[0] = 1.0;
    return aw;
  }
  const int i = g.cell_near(a, x);
  if (cfd::face_axis(loc) == a) {
    // Along a face field's own axis the tent spans the cell's two faces; both exist (at a
    // non-periodic side the boundary face, which keeps its boundary value: the wall takes it).
    aw.first = i;
    aw.count = 2;
    const double t = std::clamp((x - g.face(a, i)) / g.width(a, i), 0.0, 1.0);
    aw.w[0] = 1.0 - t;
    aw.w[1] = t;
    return aw;
  }
  // The centre below x and the one above it.
  const int j = x < g.centre(a, i) ? i - 1 : i;
  const double c0 = g.centre(a, j), c1 = g.centre(a, j + 1);
  const double t = std::clamp((x - c0) / (c1 - c0), 0.0, 1.0);
  aw.first = j;
  aw.count = 2;
  aw.w[0] = 1.0 - t;
  aw.w[1] = t;
  if (!g.periodic(a)) {
    // Centres outside the box stand for nothing: their share goes to the one inside.
    if (j < 0) {
      aw.first = 0;
      aw.count = 1;
      aw.w[0] = 1.0;
    } else if (j + 1 >= g.cells(a)) {
      aw.count = 1;
      aw.w[0] = 1.0;
    }
  }
  return aw;
}

// The nearest local patch by the search below, found directly, or -1 when no patch holding a
// footprint cell is local. Along each axis the patches holding one of the footprint's cells
// (at most two) are all one distance d_a from it, every other patch at least d_a + 1; so the
// patches made of these choices are the nearest, equally near, and the search takes the first
// local one (lowest index).
int nearest_holding(const FluidLayout& layout, const std::array<AxisWeights, 3>& aw) {
  std::array<std::array<int, 2>, 3> along{};
  std::array<int, 3> n{};
  for (int a = 0; a < 3; ++a) {
    for (int c = aw[a].first; c < aw[a].first + aw[a].count; ++c) {
      if (c < 0 || c >= layout.grid().cells(a)) continue;
      const int p = layout.patch_along(a, c);
      if (n[a] == 0 || along[a][n[a] - 1] != p) along[a][n[a]++] = p;
    }
    if (n[a] == 0) return -1;
  }
  int best = -1;
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i) {
        const int local =
            layout.local_of(layout.patch_index({along[0][i], along[1][j], along[2][k]}));
        if (local >= 0 && (best < 0 || local < best)) best = local;
      }
  return best;
}

// Whether the array `f` holds the whole footprint.
bool holds(const PatchArray& f, const std::array<AxisWeights, 3>& aw) {
  for (int a = 0; a < 3; ++a)
    if (aw[a].first < f.first(a) || aw[a].first + aw[a].count > f.last(a)) return false;
  return true;
}

// Local patch whose array holds the whole footprint: the one owning x's cell, else the nearest
// (by cells outside it, then the lowest index) among those whose ghosts hold it; -1 if none.
// The direct look-up first (the search costs a pass over the rank's patches per particle).
// The nearest alone is not enough: a particle that crossed into another rank's block since the
// last rebuild may be as near (in cells) to a patch two blocks off along one axis as to its old
// one, whose ghosts hold it.
int patch_for(const FluidLayout& layout, const std::vector<PatchArray>& parts,
              const std::array<AxisWeights, 3>& aw) {
  if (const int k = nearest_holding(layout, aw); k >= 0) return k;
  int best = -1;
  long best_dist = std::numeric_limits<long>::max();
  for (std::size_t k = 0; k < layout.local().size(); ++k) {
    if (!holds(parts[k], aw)) continue;
    const cfd::Patch& p = layout.local_patch(static_cast<int>(k));
    long dist = 0;
    for (int a = 0; a < 3; ++a) {
      const int lo = aw[a].first, hi = aw[a].first + aw[a].count - 1;
      dist += std::max(0, p.lo[a] - lo) + std::max(0, hi - (p.lo[a] + p.n[a] - 1));
    }
    if (dist < best_dist) {
      best_dist = dist;
      best = static_cast<int>(k);
    }
  }
  return best;
}

} // namespace

Footprint footprint(const FluidLayout& layout, const std::vector<PatchArray>& parts, const Vec3& x,
                    Loc loc) {
  const FluidGrid& g = layout.grid();
  Footprint fp;
  fp.aw = {axis_weights(g, 0, x.x, loc), axis_weights(g, 1, x.y, loc),
           axis_weights(g, 2, x.z, loc)};
  fp.k = patch_for(layout, parts, fp.aw);
  if (fp.k < 0)
    throw RunError("deposit: a particle at (" + std::to_string(x.x) + ", " + std::to_string(x.y) +
                   ", " + std::to_string(x.z) +
                   ") lies outside its rank's fluid patches and their ghosts");
  return fp;
}

namespace {

// fn(element, weight) over the footprint.
template <class F> void for_footprint(const Footprint& fp, F&& fn) {
  const auto& aw = fp.aw;
  for (int c = 0; c < aw[2].count; ++c)
    for (int b = 0; b < aw[1].count; ++b)
      for (int a = 0; a < aw[0].count; ++a)
        fn(aw[0].first + a, aw[1].first + b, aw[2].first + c, aw[0].w[a] * aw[1].w[b] * aw[2].w[c]);
}

} // namespace

void deposit(const Footprint& fp, std::vector<PatchArray>& parts, double amount) {
  PatchArray& f = parts[fp.k];
  for_footprint(fp, [&](int i, int j, int k, double w) { f(i, j, k) += amount * w; });
}

double gather(const Footprint& fp, const std::vector<PatchArray>& parts) {
  const PatchArray& f = parts[fp.k];
  double v = 0.0;
  for_footprint(fp, [&](int i, int j, int k, double w) { v += w * f(i, j, k); });
  return v;
}

void deposit(const FluidLayout& layout, std::vector<PatchArray>& parts, const Vec3& x,
             double amount, Loc loc) {
  deposit(footprint(layout, parts, x, loc), parts, amount);
}

double gather(const FluidLayout& layout, const std::vector<PatchArray>& parts, const Vec3& x,
              Loc loc) {
  return gather(footprint(layout, parts, x, loc), parts);
}

std::vector<PatchArray> solid_fraction(const FluidLayout& layout, const cfd::FluidHalo& centre_halo,
                                       const std::vector<Vec3>& x,
                                       const std::vector<double>& volume) {
  std::vector<PatchArray> parts;
  for (std::size_t k = 0; k < layout.local().size(); ++k)
    parts.push_back(layout.make_array(static_cast<int>(k), Loc::Centre));
  for (std::size_t i = 0; i < x.size(); ++i) deposit(layout, parts, x[i], volume[i]);
  centre_halo.accumulate(parts);
  const FluidGrid& g = layout.grid();
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const cfd::Patch& p = layout.local_patch(static_cast<int>(k));
    for (int c = p.lo[2]; c < p.lo[2] + p.n[2]; ++c)
      for (int b = p.lo[1]; b < p.lo[1] + p.n[1]; ++b)
        for (int a = p.lo[0]; a < p.lo[0] + p.n[0]; ++a)
          parts[k](a, b, c) /= g.width(0, a) * g.width(1, b) * g.width(2, c);
  }
  return parts;
}

} // namespace pstac::coupling
