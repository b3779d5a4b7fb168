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

} // namespace pstac::cfd
