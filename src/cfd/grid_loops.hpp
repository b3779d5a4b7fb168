// Small index helpers shared by the CFD stencils: Vec3 components by axis, shifted indices,
// and the loop over a patch's owned cells.
#pragma once

#include "cfd/fluid_layout.hpp"
#include "core/vec3.hpp"

#include <array>

namespace pstac::cfd {

inline double comp(const Vec3& v, int a) {
  return a == 0 ? v.x : (a == 1 ? v.y : v.z);
}
inline double& comp_ref(Vec3& v, int a) {
  return a == 0 ? v.x : (a == 1 ? v.y : v.z);
}

// x moved by `by` along axis a.
inline std::array<int, 3> shifted(std::array<int, 3> x, int a, int by) {
  x[a] += by;
  return x;
}

// fn(x) for every cell that local patch k owns, x fastest.
template <class F> void for_owned_cells(const FluidLayout& layout, int k, F&& fn) {
  const Patch& p = layout.local_patch(k);
  std::array<int, 3> x{};
  for (x[2] = p.lo[2]; x[2] < p.lo[2] + p.n[2]; ++x[2])
    for (x[1] = p.lo[1]; x[1] < p.lo[1] + p.n[1]; ++x[1])
      for (x[0] = p.lo[0]; x[0] < p.lo[0] + p.n[0]; ++x[0]) fn(x);
}

// fn(face, high) for the faces of component c on local patch k that lie on a non-periodic
// domain side normal to c (high: the upper side).
template <class F> void for_boundary_faces(const FluidLayout& layout, int k, int c, F&& fn) {
  const FluidGrid& g = layout.grid();
  const Patch& p = layout.local_patch(k);
  for (int h = 0; h < 2; ++h) {
    if (!layout.on_boundary(k, c, h == 1)) continue;
    std::array<int, 3> x{};
    x[c] = h == 1 ? g.cells(c) : 0;
    const int b = (c + 1) % 3, d = (c + 2) % 3;
    for (x[d] = p.lo[d]; x[d] < p.lo[d] + p.n[d]; ++x[d])
      for (x[b] = p.lo[b]; x[b] < p.lo[b] + p.n[b]; ++x[b]) fn(x, h == 1);
  }
}

} // namespace pstac::cfd
