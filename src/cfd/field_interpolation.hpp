// Point values of the staggered fields: the cell holding a point and linear interpolation.
#pragma once

#include "cfd/fluid_grid.hpp"
#include "cfd/grid_loops.hpp"
#include "cfd/patch_array.hpp"

#include <array>

namespace pstac::cfd {

// Index i with face(a, i) <= x < face(a, i + 1) over the domain's cells, or -1 outside.
int cell_along(const FluidGrid& g, int a, double x);

// The stencil of linear interpolation at x of a field at `loc`, x in cell `cell`: the first
// of the two stored elements per axis (i0) and the weight of the second (t). On the face axis
// the faces of the cell, on the others the centres on either side of x; 2D grids' z: one.
struct Stencil {
  std::array<int, 3> i0{};
  std::array<double, 3> t{};
  int kz = 2; // elements along z (1 on a 2D grid)
};
Stencil interpolation_stencil(const FluidGrid& g, Loc loc, const std::array<int, 3>& cell,
                              const Vec3& x);

// Whether the stencil's elements all lie in f's stored box.
bool stencil_inside(const Stencil& s, const PatchArray& f);

// The interpolated value: value(i, j, k) gives the element at the stored index.
template <class F> double interpolate(const Stencil& s, F&& value) {
  double v = 0.0;
  for (int dz = 0; dz < s.kz; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) {
        const double w = (dx ? s.t[0] : 1.0 - s.t[0]) * (dy ? s.t[1] : 1.0 - s.t[1]) *
                         (s.kz == 1 ? 1.0 : (dz ? s.t[2] : 1.0 - s.t[2]));
        v += w * value(s.i0[0] + dx, s.i0[1] + dy, s.i0[2] + dz);
      }
  return v;
}

// Linear interpolation of a field at `loc` on one patch's array, around cell `cell`, at x.
inline double interpolate(const FluidGrid& g, const PatchArray& f, Loc loc,
                          const std::array<int, 3>& cell, const Vec3& x) {
  return interpolate(interpolation_stencil(g, loc, cell, x),
                     [&](int i, int j, int k) { return f(i, j, k); });
}

} // namespace pstac::cfd
