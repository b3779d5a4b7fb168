// The regularised delta function of the immersed-boundary method (Roma, Peskin & Berger 1999).
#pragma once

#include "core/hd.hpp"

#include <cmath>

namespace pstac::cfd {

// Roma et al.'s three-point kernel phi(r), r in cell widths: support |r| < 1.5, sum over the
// grid points 1 and first moment 0 for any offset, so interpolation and spreading with it
// conserve force and torque.
PSTAC_HD double roma_phi(double r) {
  r = fabs(r);
  if (r <= 0.5) return (1.0 + sqrt(1.0 - 3.0 * r * r)) / 3.0;
  if (r <= 1.5) {
    const double s = 1.0 - r;
    return (5.0 - 3.0 * r - sqrt(1.0 - 3.0 * s * s)) / 6.0;
  }
  return 0.0;
}

// Half-width of the kernel's support, in cells.
constexpr double kDeltaSupport = 1.5;

} // namespace pstac::cfd
