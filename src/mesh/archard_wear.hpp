// Archard's wear law: the volume a surface loses to a contact is k F_n s / H, with k the
// (dimensionless) wear coefficient, F_n the normal load, s the sliding distance and H the worn
// surface's hardness.
#pragma once

#include "core/hd.hpp"

namespace pstac::mesh {

struct ArchardParams {
  double coefficient = 0.0; // k (0: no wear)
  double hardness = 0.0;    // H (Pa), > 0 when k > 0
};

// The volume worn off (m³) by a normal load (N, tension counts as none) sliding `distance` (m).
PSTAC_HD double archard_volume(const ArchardParams& p, double normal_force, double distance) {
  if (!(normal_force > 0.0) || p.coefficient == 0.0) return 0.0;
  return p.coefficient * normal_force * distance / p.hardness;
}

} // namespace pstac::mesh
