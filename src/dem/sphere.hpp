// Mass and moment of inertia of a solid sphere (host and device).
#pragma once

#include "core/hd.hpp"
#include "dem/contact/pair_geometry.hpp"

namespace pstac::dem {

// The operation order is fixed: particle masses, hence results, stay bitwise as before.
PSTAC_HD double sphere_mass(double density, double r) {
  return density * 4.0 / 3.0 * kPi * r * r * r;
}

PSTAC_HD double sphere_inertia(double mass, double r) {
  return 0.4 * mass * r * r;
}

} // namespace pstac::dem
