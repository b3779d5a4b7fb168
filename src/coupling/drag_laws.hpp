// Fluid drag on a particle: Schiller–Naumann (a single sphere), Di Felice and Gidaspow (a sphere in
// a bed).
#pragma once

#include "core/hd.hpp"
#include "core/vec3.hpp"
#include "dem/contact/pair_geometry.hpp"

#include <cmath>

namespace pstac::coupling {

// Particle Reynolds number rho_f eps |u - v| d / mu; eps (the fluid fraction) = 1 for a single
// sphere in a clear fluid.
PSTAC_HD double particle_reynolds(double rho_f, double mu, double d, double slip_speed,
                                  double eps = 1.0) {
  return rho_f * eps * slip_speed * d / mu;
}

// Schiller & Naumann (1933): C_D = 24/Re (1 + 0.15 Re^0.687) up to Re = 1000, Newton's 0.44
// above (the two meet within 0.4 %).
PSTAC_HD double schiller_naumann_cd(double re) {
  return re < 1000.0 ? 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44;
}

// Drag on a sphere of diameter d moving at v in fluid moving at u (slip = u - v):
// F = C_D (rho_f/2) (pi d^2/4) |slip| slip, written as Stokes' 3 pi mu d slip times
// C_D Re / 24 so that it stays finite as the slip vanishes.
PSTAC_HD Vec3 schiller_naumann_force(const Vec3& slip, double d, double rho_f, double mu) {
  const double s = std::sqrt(dot(slip, slip));
  const double re = particle_reynolds(rho_f, mu, d, s);
  const double correction = re < 1000.0 ? 1.0 + 0.15 * std::pow(re, 0.687) : 0.44 * re / 24.0;
  return slip * (3.0 * dem::kPi * mu * d * correction);
}

// Di Felice (1994)'s exponent of the voidage function eps^-chi: 3.7 in creeping flow, least
// (3.05) at Re = 10^1.5, back to 3.7 in the Newton regime.
PSTAC_HD double di_felice_chi(double re) {
  if (!(re > 0.0)) return 3.7;
  const double l = 1.5 - std::log10(re);
  return 3.7 - 0.65 * std::exp(-0.5 * l * l);
}

// Drag on a sphere among others, the fluid fraction around it eps (the form of Zhou et al.
// 2010, table 2): F = C_D0 (rho_f/2) (pi d^2/4) eps^2 |slip| slip eps^-chi, with Dallavalle's
// C_D0 = (0.63 + 4.8 / sqrt(Re))^2 and Re = rho_f eps d |slip| / mu. Written with C_D0 Re =
// (0.63 sqrt(Re) + 4.8)^2, finite as the slip vanishes: F = (pi/8) mu d eps^(1-chi) C_D0 Re slip.
PSTAC_HD Vec3 di_felice_force(const Vec3& slip, double d, double rho_f, double mu, double eps) {
  const double s = std::sqrt(dot(slip, slip));
  const double re = particle_reynolds(rho_f, mu, d, s, eps);
  const double root = 0.63 * std::sqrt(re) + 4.8;
  return slip * (0.125 * dem::kPi * mu * d * std::pow(eps, 1.0 - di_felice_chi(re)) * root * root);
}

// Gidaspow (1994): Ergun's equation below a fluid fraction of 0.8 and Wen & Yu's correlation
// above (the two do not meet: the law jumps at 0.8, as published). The momentum exchange
// coefficient per mixture volume beta, f = beta (u - v), on one sphere F = beta V_p / (1 - eps)
// (u - v) (each sphere's share of the solids). In model A a uniform bed then holds Ergun's
// pressure gradient exactly: eps grad p = beta U / eps for the superficial velocity U.
PSTAC_HD Vec3 gidaspow_force(const Vec3& slip, double d, double rho_f, double mu, double eps) {
  const double s = std::sqrt(dot(slip, slip));
  const double solid = 1.0 - eps;
  double beta_v; // beta V_p / (1 - eps)
  const double vp = dem::kPi * d * d * d / 6.0;
  if (eps < 0.8) {
    beta_v = (150.0 * solid * mu / (eps * d * d) + 1.75 * rho_f * s / d) * vp;
  } else {
    // (3/4) C_D eps rho |slip| / d eps^-2.65 V_p, with C_D Re = 24 (1 + 0.15 Re^0.687):
    // finite as the slip vanishes.
    const double re = particle_reynolds(rho_f, mu, d, s, eps);
    const double cd_re = re < 1000.0 ? 24.0 * (1.0 + 0.15 * std::pow(re, 0.687)) : 0.44 * re;
    beta_v = 0.75 * cd_re * mu / (d * d) * std::pow(eps, -2.65) * vp;
  }
  return slip * beta_v;
}

} // namespace pstac::coupling
