// Mindlin–Deresiewicz micro-slip tangential law: the stiffness falls as the tangential force
// nears the Coulomb limit (slip annulus), with Masing's rules for unloading and reloading.
#pragma once

#include "dem/contact/contact_types.hpp"
#include "dem/contact/pair_geometry.hpp"
#include "dem/contact/tangential_history.hpp"

namespace pstac::dem {

// Tangent stiffness of a micro-slip branch, k0 θ with θ = (1 − u)^{1/3}:
//   virgin loading from zero force:  u = t / L
//   unloading or reloading (Masing): u = (t − t_o) / (2 L), from the branch's origin t_o
// where t is the elastic force along the branch's direction of travel and L the Coulomb limit
// μ|Fn|. At constant L, virgin loading then follows Mindlin–Deresiewicz's closed form
// T = L (1 − (1 − s/s*)^{3/2}), s* = 3 L / (2 k0), and unloading from T* is the virgin curve
// doubled in both axes (Masing), which closes the hysteresis loop of a tangential cycle.
PSTAC_HD double microslip_stiffness(double k0, double limit, double t, double origin, bool masing) {
  const double u = masing ? (t - origin) / (2.0 * limit) : t / limit;
  return u < 1.0 ? k0 * cbrt(1.0 - u) : 0.0;
}

// One step of the micro-slip law. State (ContactHistory):
//   fe          the elastic tangential force on i (N), in the tangent plane;
//   ms.x        the origin t_o of the current branch (force at the last reversal), signed
//               along the direction of the resisting force -fe;
//   ms.y        the branch: 0 none yet, ±1 virgin, ±2 Masing; the sign is the direction of
//               travel relative to -fe;
//   ms.z        the no-slip stiffness k0 of the previous step.
// Steps: fe turns into the tangent plane; if k0 fell (a Hertz contact unloading, its contact
// radius a shrinking), fe and t_o shrink with it, k0/k0_prev = a/a_prev, as in the simplified
// model of Thornton, Cummins & Cleary (2011): a purely incremental force would keep its value
// while the contact that carries it shrinks, and scaling with the normal load instead throws
// away more of the tangential strain energy a rebounding sphere gets back (C&O test 4 at 5
// degrees: e_t = 0.71, against 0.76 with the radius ratio); a reversal of the tangential motion
// starts a Masing branch at the current force; a Masing branch that passes the magnitude of its
// origin rejoins the virgin curve (Masing's memory rule); the component of the displacement along
// the force follows the branch stiffness, the perpendicular one the same tangent stiffness; then
// the dashpot γt v_t is added and the total capped at the limit, the spring alone carrying it when
// sliding (as in tangential_history()). k0 is the no-slip stiffness: Mindlin's 8 G* a for
// Hertz contacts, kt_ratio · Kn for the linear law. The caller must zero the state when a
// contact starts.
PSTAC_HD TangentialResult tangential_microslip(double k0, double gt, double limit, const Vec3& n,
                                               const Vec3& v_t, double dt, Vec3& fe, Vec3& ms) {
  rotate_into_tangent_plane(fe, n);
  if (limit <= 0.0) { // no load, no friction: the contact forgets its tangential state
    fe = Vec3{};
    ms = Vec3{};
    return {Vec3{}, true};
  }
  double origin = ms.x;
  if (ms.z > k0) {
    const double shrink = k0 / ms.z;
    fe *= shrink;
    origin *= shrink;
  }
  const Vec3 d = v_t * dt;
  const double t = norm(fe);
  const double dn = norm(d);
  // e: direction of the resisting force (along the accumulated displacement).
  const Vec3 e = t > 0.0 ? fe * (-1.0 / t) : (dn > 0.0 ? d * (1.0 / dn) : Vec3{});
  const double along = dot(d, e);
  const Vec3 across = d - e * along;
  double sigma = ms.y > 0.0 ? 1.0 : (ms.y < 0.0 ? -1.0 : 0.0);
  bool masing = fabs(ms.y) > 1.5;
  if (sigma == 0.0) { // first motion: virgin loading along it
    sigma = 1.0;
    masing = false;
    origin = 0.0;
  } else if (along * sigma < 0.0) { // reversal: a Masing branch from the current force
    origin = t;
    sigma = -sigma;
    masing = true;
  }
  if (masing && sigma * t >= fabs(origin)) { // past its mirror point: back on the virgin curve
    masing = false;
    origin = 0.0;
  }
  const double k = microslip_stiffness(k0, limit, sigma * t, sigma * origin, masing);
  const double t_new = t + k * along;
  const Vec3 tau = e * t_new + across * k; // resisting force after the step
  fe = tau * -1.0;
  Vec3 ft = fe - v_t * gt;
  bool sliding = false;
  const double f2 = norm2(ft);
  if (f2 > limit * limit) {
    ft *= limit / sqrt(f2);
    fe = ft;
    sliding = true;
    masing = false; // at the limit the contact is fully slipping: virgin curve at u = 1
    origin = 0.0;
    sigma = 1.0;
  } else if (t_new < 0.0) {
    // The force passed through zero: -fe now points against e, so the branch's sign and
    // origin, stored relative to -fe, flip.
    sigma = -sigma;
    origin = -origin;
  }
  ms = Vec3{origin, sigma * (masing ? 2.0 : 1.0), k0};
  return {ft, sliding};
}

} // namespace pstac::dem
