#include "cfd/fluid_grid.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

namespace pstac::cfd {

FluidGrid::FluidGrid(const std::array<AxisSpec, 3>& axes, int dims,
                     const std::array<bool, 3>& periodic, int ghost, const std::string& where)
    : dims_(dims) {
  if (dims != 2 && dims != 3) throw InputError(where + ": dims must be 2 or 3");
  static const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    const bool flat = dims == 2 && a == 2;
    AxisSpec s = axes[a];
    if (flat) {
      s.cells = 1;
      s.grading = Grading::Uniform;
    }
    const std::vector<double> f = face_coordinates(s, where + " " + names[a]);
    n_[a] = static_cast<int>(f.size()) - 1;
    g_[a] = flat ? 0 : ghost;
    periodic_[a] = flat ? false : periodic[a];
    if (!flat && n_[a] < ghost)
      throw InputError(where + ": " + names[a] + " needs at least " + std::to_string(ghost) +
                       " cells");
    const int n = n_[a], g = g_[a];
    face_[a].assign(n + 1 + 2 * g, 0.0);
    for (int i = 0; i <= n; ++i) face_[a][i + g] = f[i];
    for (int k = 1; k <= g; ++k) {
      if (periodic_[a]) {
        face_[a][g - k] = f[0] - (f[n] - f[n - k]);
        face_[a][g + n + k] = f[n] + (f[k] - f[0]);
      } else {
        face_[a][g - k] = f[0] - (f[k] - f[0]);
        face_[a][g + n + k] = f[n] + (f[n] - f[n - k]);
      }
    }
    const std::vector<double>& fa = face_[a];
    const double h = (fa.back() - fa.front()) / static_cast<double>(fa.size() - 1);
    bool uniform = true;
    for (std::size_t i = 1; i < fa.size() && uniform; ++i)
      uniform = std::fabs(fa[i] - fa[i - 1] - h) <= 1e-9 * h;
    if (uniform) inv_width_[a] = 1.0 / h;
  }
}

double FluidGrid::min_width(int a) const {
  double w = width(a, 0);
  for (int i = 1; i < n_[a]; ++i) w = std::min(w, width(a, i));
  return w;
}

int FluidGrid::cell_near(int a, double x) const {
  int lo = -ghost(a), hi = cells(a) + ghost(a);
  if (x <= face(a, lo)) return lo;
  if (x >= face(a, hi)) return hi - 1;
  if (inv_width_[a] > 0.0) {
    // A uniform axis: the guess from the width, then the faces decide (as the search would).
    int i = std::clamp(lo + static_cast<int>((x - face(a, lo)) * inv_width_[a]), lo, hi - 1);
    while (i > lo && face(a, i) > x) --i;
    while (i + 1 < hi && face(a, i + 1) <= x) ++i;
    return i;
  }
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    (face(a, mid) <= x ? lo : hi) = mid;
  }
  return lo;
}

} // namespace pstac::cfd
