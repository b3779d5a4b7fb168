// contact_force(): the one entry point the CPU and CUDA paths call for any material pair.
#pragma once

#include "dem/contact/cohesion.hpp"
#include "dem/contact/contact_types.hpp"
#include "dem/contact/coulomb_slider.hpp"
#include "dem/contact/hertz_normal.hpp"
#include "dem/contact/linear_normal.hpp"
#include "dem/contact/rolling_resistance.hpp"
#include "dem/contact/tangential_history.hpp"
#include "dem/contact/tangential_microslip.hpp"

namespace pstac::dem {

// Builds the contact of sphere i (x_i, r_i) with sphere j; overlap <= 0 means no contact.
// n points from j to i; the contact point sits at distance r - δ/2 from each centre.
PSTAC_HD_ALWAYS_INLINE ContactInput sphere_sphere_contact(const Vec3& dx /* x_i - x_j */,
                                                          double dist, double r_i, double r_j,
                                                          double m_i, double m_j, const Vec3& v_i,
                                                          const Vec3& v_j, const Vec3& w_i,
                                                          const Vec3& w_j, double dt) {
  ContactInput c;
  c.n = dx / dist;
  c.overlap = r_i + r_j - dist;
  c.r_i = r_i;
  c.r_j = r_j;
  c.m_i = m_i;
  c.m_j = m_j;
  const double a_i = r_i - 0.5 * c.overlap;
  const double a_j = r_j - 0.5 * c.overlap;
  c.v_rel = (v_i + cross(w_i, c.n * (-a_i))) - (v_j + cross(w_j, c.n * a_j));
  c.w_rel = w_i - w_j;
  c.dt = dt;
  return c;
}

// Contact of sphere i with a wall whose surface point nearest to i has velocity v_wall.
// n points from the wall to i; the wall does not spin relative to its own surface motion.
PSTAC_HD ContactInput sphere_wall_contact(const Vec3& n, double overlap, double r_i, double m_i,
                                          const Vec3& v_i, const Vec3& w_i, const Vec3& v_wall,
                                          const Vec3& w_wall, double dt) {
  ContactInput c;
  c.n = n;
  c.overlap = overlap;
  c.r_i = r_i;
  c.r_j = 0.0;
  c.m_i = m_i;
  c.m_j = 0.0;
  const double a_i = r_i - 0.5 * overlap;
  c.v_rel = (v_i + cross(w_i, n * (-a_i))) - v_wall;
  c.w_rel = w_i - w_wall;
  c.dt = dt;
  return c;
}

// Normal law, then cohesion, then the tangential and rolling laws, chosen at run time by the
// pair's enums (one function for every combination; no template instance per combination).
// The net normal force fn (repulsion minus cohesion) is what the Coulomb limit μ|fn| and the
// rolling limit μ_r R* |fn| use: with cohesion a contact pulled to zero net load can slide
// freely. (JKR-based models, e.g. Thornton's, raise the limit to μ(fn + 2 Fc) instead; that
// is not done here.) At zero strength each extension leaves the thesis model's output
// bit-identical: the extension's code is skipped, not evaluated with zeros.
PSTAC_HD_ALWAYS_INLINE ContactOutput contact_force(const PairParams& p, const ContactInput& c,
                                                   ContactHistory& h) {
  const double v_n = dot(c.v_rel, c.n);
  const Vec3 v_t = c.v_rel - c.n * v_n;

  NormalResult nr;
  switch (p.normal) {
  case NormalLaw::Hertz:
    nr = hertz_normal(p, c, v_n);
    break;
  default:
    nr = linear_normal(p, c, v_n);
    break;
  }

  double fn = nr.force;
  if (p.cohesion != CohesionLaw::None) {
    const double fc = cohesion_force(p, c);
    if (fc > 0.0) fn -= fc;
  }
  const double fn_abs = fabs(fn);

  ContactOutput out;
  Vec3 ft;
  switch (p.tangential) {
  case TangentialLaw::History:
  case TangentialLaw::MicroSlip: {
    const double kt = p.normal == NormalLaw::Hertz
                          ? mindlin_stiffness(p, equivalent_radius(c.r_i, c.r_j), c.overlap)
                          : p.kt_ratio * nr.stiffness;
    const double gt = p.gt_ratio * nr.damping, limit = p.friction * fn_abs;
#ifdef __CUDA_ARCH__
    // Device code has no storage for the micro-slip branch state, and select_backend() refuses
    // a run that uses the law on the GPU; leaving it out of the device build keeps the force
    // kernels' register count as it was.
    const TangentialResult tr = tangential_history(kt, gt, limit, c.n, v_t, c.dt, h.tangential);
#else
    const TangentialResult tr =
        p.tangential == TangentialLaw::History
            ? tangential_history(kt, gt, limit, c.n, v_t, c.dt, h.tangential)
            : tangential_microslip(kt, gt, limit, c.n, v_t, c.dt, h.tangential, h.microslip);
#endif
    ft = tr.force;
    out.sliding = tr.sliding;
    break;
  }
  default:
    ft = coulomb_slider(p, fn, v_t);
    out.sliding = true; // the slider is always at its limit
    break;
  }

  if (p.rolling != RollingLaw::None && p.rolling_friction > 0.0) {
    const double r_eq = equivalent_radius(c.r_i, c.r_j);
    const double limit = p.rolling_friction * r_eq * fn_abs;
    const Vec3 w_roll = rolling_velocity(c.w_rel, c.n);
    if (p.rolling == RollingLaw::ConstantTorque) {
      out.torque_r = rolling_constant_torque(limit, w_roll);
    } else {
      const double k_r = rolling_stiffness(p, nr.stiffness, r_eq);
      const double c_r = rolling_damping(p, k_r, rolling_inertia(c.m_i, c.r_i, c.m_j, c.r_j));
      out.torque_r = rolling_elastic_plastic(k_r, c_r, limit, c.n, w_roll, c.dt, h.rolling).torque;
    }
  }

  out.normal_force = fn;
  out.force = c.n * fn + ft;
  const Vec3 lever = c.n * (-(c.r_i - 0.5 * c.overlap));
  out.torque_t = cross(lever, ft);
  return out;
}

} // namespace pstac::dem
