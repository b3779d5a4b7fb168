#include "cfd/field_interpolation.hpp"

namespace pstac::cfd {

int cell_along(const FluidGrid& g, int a, double x) {
  if (x < g.lo(a) || x > g.hi(a)) return -1;
  int lo = 0, hi = g.cells(a);
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (g.face(a, mid) <= x ? lo : hi) = mid;
  }
  return lo;
}

Stencil interpolation_stencil(const FluidGrid& g, Loc loc, const std::array<int, 3>& cell,
                              const Vec3& x) {
  Stencil s;
  s.kz = g.dims() == 2 ? 1 : 2;
  for (int a = 0; a < 3; ++a) {
    const double xa = comp(x, a);
    if (g.dims() == 2 && a == 2) {
      s.i0[a] = 0;
      s.t[a] = 0.0;
      continue;
    }
    if (face_axis(loc) == a) {
      s.i0[a] = cell[a];
      s.t[a] = (xa - g.face(a, s.i0[a])) / g.width(a, s.i0[a]);
    } else {
      s.i0[a] = xa >= g.centre(a, cell[a]) ? cell[a] : cell[a] - 1;
      s.t[a] = (xa - g.centre(a, s.i0[a])) / g.centre_gap(a, s.i0[a] + 1);
    }
  }
  return s;
}

bool stencil_inside(const Stencil& s, const PatchArray& f) {
  for (int a = 0; a < 3; ++a) {
    const int n = a == 2 ? s.kz : 2;
    if (s.i0[a] < f.first(a) || s.i0[a] + n > f.last(a)) return false;
  }
  return true;
}

} // namespace pstac::cfd
