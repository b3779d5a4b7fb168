// The parallel-bond model of Potyondy & Cundall (2004): a cement disc of radius R̄ between two
// grains, with normal and shear stiffness per unit area, carrying a force and a bending and a
// twisting moment; it breaks when its peak tensile or shear stress reaches its strength.
#pragma once

#include "dem/contact/bond_law.hpp"

namespace pstac::dem {

struct ParallelBondParams {
  double radius_factor = 1.0;    // λ̄: R̄ = λ̄ min(r_i, r_j)
  double modulus = 0.0;          // Ē_c: k̄_n = Ē_c / (r_i + r_j) (Pa/m per unit area)
  double stiffness_ratio = 2.5;  // k̄_n / k̄_s
  double tensile_strength = 0.0; // σ̄_c (Pa)
  double shear_strength = 0.0;   // τ̄_c (Pa)
};

// The disc's section: radius, area, second moment (bending) and polar moment (twist).
struct BondSection {
  double radius = 0.0, area = 0.0, inertia = 0.0, polar = 0.0;
};

PSTAC_HD BondSection bond_section(const ParallelBondParams& p, double r_i, double r_j) {
  BondSection s;
  s.radius = p.radius_factor * (r_i < r_j ? r_i : r_j);
  const double r2 = s.radius * s.radius;
  s.area = kPi * r2;
  s.inertia = 0.25 * kPi * r2 * r2;
  s.polar = 2.0 * s.inertia;
  return s;
}

// k̄_n A: the bond's normal stiffness as a spring (N/m), for the time step and its damping.
PSTAC_HD double parallel_bond_stiffness(const ParallelBondParams& p, double r_i, double r_j) {
  return p.modulus / (r_i + r_j) * bond_section(p, r_i, r_j).area;
}

// The bond's force and moments this step, in total form: the stretch d - d0 and the shear
// displacement (as the thesis' bond, at the bond point) give F̄_n = -k̄_n A (d - d0) n and
// F̄_s = -k̄_s A Δ_t; the ends' relative rotation, split into twist about n and bend across it
// and integrated (the bend kept in the tangent plane), gives M̄_t = -k̄_s J θ_t n and
// M̄_b = -k̄_n I θ_b on i (the opposite on j). Peak stresses on the disc's rim:
// σ = k̄_n ((d - d0) + R̄ |θ_b|) (tension positive: compression never breaks it) and
// τ = k̄_s (|Δ_t| + R̄ |θ_t|). It breaks in tension when σ >= σ̄_c, else in shear when
// τ >= τ̄_c. `b.damping` is a dashpot on the normal and shear rates. Rotation must be on for
// the moments to act (with it off the grains cannot turn and the moments do nothing).
PSTAC_HD BondForce parallel_bond_force(BondState& b, const ParallelBondParams& p, const BondEnds& e,
                                       double dt) {
  BondForce out;
  const BondFrame f = bond_frame(e);
  const BondSection sec = bond_section(p, e.r_i, e.r_j);
  const double kn = p.modulus / (e.r_i + e.r_j), ks = kn / p.stiffness_ratio;
  rotate_into_tangent_plane(b.shear, f.n);
  rotate_into_tangent_plane(b.bend, f.n);
  b.shear += f.vt * dt;
  const Vec3 w = e.w_i - e.w_j;
  const double wt = dot(w, f.n);
  b.twist += wt * dt;
  b.bend += (w - f.n * wt) * dt;
  out.stretch = f.d - b.length0;
  const double sigma = kn * (out.stretch + sec.radius * norm(b.bend));
  const double tau = ks * (norm(b.shear) + sec.radius * (b.twist < 0.0 ? -b.twist : b.twist));
  if (sigma >= p.tensile_strength || tau >= p.shear_strength) {
    out.broken = true;
    out.by_tension = sigma >= p.tensile_strength;
    return out;
  }
  out.force = f.n * (-kn * sec.area * out.stretch - b.damping * f.vn);
  add_shear_force(out, f, b.shear * (-ks * sec.area) - f.vt * b.damping);
  const Vec3 moment = f.n * (-ks * sec.polar * b.twist) + b.bend * (-kn * sec.inertia);
  out.torque_i += moment;
  out.torque_j += moment * -1.0;
  return out;
}

} // namespace pstac::dem
