// FluidGrid: the global staggered (MAC) grid: cell faces per axis, graded, with ghost layers.
#pragma once

#include "cfd/graded_axis.hpp"

#include <array>
#include <vector>

namespace pstac::cfd {

// Pressure lives at cell centres, velocity component a on the faces normal to axis a (face i
// is the low face of cell i). Indices are global; ghost cells and faces continue them past
// the domain (negative, or beyond n), with widths mirrored at walls and wrapped across
// periodic axes, so that a stencil at the boundary reads the distances its ghosts stand for.
class FluidGrid {
public:
  // dims 2: the z axis has one cell, no ghosts and no w; its width scales areas and volumes.
  FluidGrid(const std::array<AxisSpec, 3>& axes, int dims, const std::array<bool, 3>& periodic,
            int ghost, const std::string& where);

  int dims() const { return dims_; }
  int cells(int a) const { return n_[a]; }
  long total_cells() const { return static_cast<long>(n_[0]) * n_[1] * n_[2]; }
  bool periodic(int a) const { return periodic_[a]; }
  // Ghost layers along axis a (0 for z in 2D).
  int ghost(int a) const { return g_[a]; }
  double face(int a, int i) const { return face_[a][i + g_[a]]; }
  double centre(int a, int i) const { return 0.5 * (face(a, i) + face(a, i + 1)); }
  double width(int a, int i) const { return face(a, i + 1) - face(a, i); }
  // Distance between the centres of cells i-1 and i (across face i).
  double centre_gap(int a, int i) const { return centre(a, i) - centre(a, i - 1); }
  double lo(int a) const { return face(a, 0); }
  double hi(int a) const { return face(a, n_[a]); }
  // Smallest cell width over the domain's cells on axis a.
  double min_width(int a) const;
  // Index i with face(a, i) <= x < face(a, i + 1), continued past the domain by the ghost
  // faces (a point may sit near a periodic side), clamped to the stored range.
  int cell_near(int a, double x) const;

private:
  int dims_;
  int n_[3];
  int g_[3];
  bool periodic_[3];
  std::vector<double> face_[3];
  // 1 / width where the axis (ghosts included) is uniform, else 0: cell_near's first guess.
  double inv_width_[3] = {0.0, 0.0, 0.0};
};

} // namespace pstac::cfd
