// Cundall–Strack tangential spring with history, Coulomb-limited (linear kt or Mindlin kt).
#pragma once

#include "dem/contact/contact_types.hpp"
#include "dem/contact/pair_geometry.hpp"

namespace pstac::dem {

struct TangentialResult {
  Vec3 force;
  bool sliding;
};

// Mindlin–Deresiewicz no-slip tangential stiffness for Hertz contacts: 8 G* sqrt(R* δ).
PSTAC_HD double mindlin_stiffness(const PairParams& p, double r_eq, double overlap) {
  return 8.0 * p.g_star * sqrt(r_eq * (overlap > 0.0 ? overlap : 0.0));
}

// One step of the spring ξ (history.tangential):
//   1. ξ is turned into the current tangent plane, keeping its length (the pair has rolled
//      or revolved since the last step);
//   2. ξ += v_t dt (v_t: tangential velocity of the contact point);
//   3. Ft = -kt ξ - γt v_t;
//   4. if |Ft| > limit (= μ|Fn|) the contact slides: Ft is scaled back onto the limit and the
//      spring alone carries it, ξ = -Ft/kt (the dashpot is off while sliding), so the spring
//      force never exceeds the limit. Resetting ξ to -(Ft + γt v_t)/kt instead (spring plus
//      dashpot giving the limit) stores a spring of size (γt|v_t| - limit)/kt pointing the
//      wrong way whenever the dashpot alone passes the limit; with Mindlin's kt ∝ sqrt(δ) at
//      first touch that spring grows as dt^-1/4 and the impact never converges in dt.
// This is the total-displacement form: with Mindlin's kt ∝ sqrt(δ) a stored ξ loses force
// as δ shrinks, which is the usual simplification of Mindlin–Deresiewicz's loading-history
// rules (no separate loading/unloading branches).
// The caller must zero ξ when a contact starts.
PSTAC_HD TangentialResult tangential_history(double kt, double gt, double limit, const Vec3& n,
                                             const Vec3& v_t, double dt, Vec3& xi) {
  rotate_into_tangent_plane(xi, n);
  xi += v_t * dt;
  Vec3 ft = xi * (-kt) - v_t * gt;
  const double f2 = norm2(ft);
  if (f2 <= limit * limit) return {ft, false};
  ft *= limit / sqrt(f2);
  xi = kt > 0.0 ? ft * (-1.0 / kt) : Vec3{};
  return {ft, true};
}

} // namespace pstac::dem
