// Bonded-particle model of the thesis (eqs. 10.1-10.6): a "cement paste" bond between two grains
// that were within the bonding distance when the sample was bonded, a normal and a shear spring
// of stiffness K_bond = γ K_n, breaking for good once K_bond |Δ_bond| reaches its strength.
#pragma once

#include "core/hd.hpp"
#include "core/vec3.hpp"
#include "dem/contact/pair_geometry.hpp"

namespace pstac::dem {

// The model's factors (table 10.1: γ 0.8, λ 20).
struct BondParams {
  double stiffness_factor = 0.8; // γ of eq. 10.1
  double strength_factor = 20.0; // λ of eq. 10.4
  // ζ of a dashpot on the bond's normal and shear rates (2 ζ sqrt(K_bond m_eq)). The thesis'
  // bond has none (0): an undamped bond rings until it breaks; a quasi-static test wants some.
  double damping_ratio = 0.0;
};

// One bond as formed: its rest length, stiffness and strength, and the shear displacement it
// has accumulated since (rotated to stay in the plane normal to the current line of centres).
struct BondState {
  double length0 = 0.0;   // centre distance at bonding (m)
  double stiffness = 0.0; // K_bond (N/m)
  double strength = 0.0;  // σ_bond,ij (N)
  double damping = 0.0;   // dashpot coefficient (N s/m)
  Vec3 shear{};           // Δ_bond,t (m)
  // Parallel bonds only: the ends' relative rotation about the line of centres (twist, rad)
  // and across it (bend, rad, kept in the tangent plane like the shear).
  double twist = 0.0;
  Vec3 bend{};
};

// Eq. 10.1: K_bond = γ K_n, with K_n the pair's normal stiffness (eq. 10.2).
PSTAC_HD double bond_stiffness(double gamma, double kn) {
  return gamma * kn;
}

// Eq. 10.4: the largest force any bond resists, λ K_bond Δ_max.
PSTAC_HD double bond_max_strength(double lambda, double k_bond, double delta_max) {
  return lambda * k_bond * delta_max;
}

// Eq. 10.3: the strength decays with the distance of the centres at bonding,
// σ_bond,ij = (φ / |C_i - C_j|) σ_bond,max (φ the grain diameter).
PSTAC_HD double bond_strength(double diameter, double length0, double max_strength) {
  return diameter / length0 * max_strength;
}

struct BondForce {
  Vec3 force{};                // on i (the side whose position comes first in dx); j gets -force
  Vec3 torque_i{}, torque_j{}; // of the shear force about each centre
  double stretch = 0.0;        // |C_i - C_j| - length0 (m), positive in tension
  bool broken = false;         // this step reached the strength: no force, the bond is gone
  bool by_tension = false;     // broken with the normal part the larger (else by shear)
};

// The two ends of a bond as the law needs them: dx = C_i - C_j, the centres' velocity
// difference v_i - v_j, the spins and radii. The bond's shear acts at the point that splits
// the line of centres in the ratio of the radii, so a pair turning rigidly (spins equal to its
// orbital rate) shears nothing.
struct BondEnds {
  Vec3 dx, v_rel, w_i, w_j;
  double r_i = 0.0, r_j = 0.0;
};

// The bond's frame this step: the unit line of centres n (from j to i), the centres' distance
// d and their distances a_i, a_j from the bond point, and the velocity of i's end relative to
// j's at that point, split along n (vn) and across it (vt). The bond point splits the line in
// the ratio of the radii, so a pair turning rigidly (spins equal to its orbital rate) has vt 0.
struct BondFrame {
  Vec3 n, vt;
  double d = 0.0, a_i = 0.0, a_j = 0.0, vn = 0.0;
};

PSTAC_HD BondFrame bond_frame(const BondEnds& e) {
  BondFrame f;
  f.d = norm(e.dx);
  f.n = e.dx * (1.0 / f.d);
  f.a_i = f.d * e.r_i / (e.r_i + e.r_j);
  f.a_j = f.d - f.a_i;
  // i's point at -a_i n, j's at +a_j n.
  const Vec3 v = e.v_rel + cross(e.w_i, f.n * (-f.a_i)) - cross(e.w_j, f.n * f.a_j);
  f.vn = dot(v, f.n);
  f.vt = v - f.n * f.vn;
  return f;
}

// The shear force at the bond point and its torques about the two centres (ends of f).
PSTAC_HD void add_shear_force(BondForce& out, const BondFrame& f, const Vec3& shear_force) {
  out.force += shear_force;
  out.torque_i += cross(f.n * (-f.a_i), shear_force);
  out.torque_j += cross(f.n * f.a_j, shear_force * -1.0);
}

// The bond's force this step, eqs. 10.5-10.6 (bond terms): -K_bond Δ_bond,n along the line of
// centres plus -K_bond Δ_bond,t across it; Δ_bond,t integrates the tangential relative velocity
// of the two ends at the bond's point over the step. With the thesis' grains (no rotation,
// spins zero) that velocity is the centres' own, so even a rigid turn of the pair shears the
// bond: such a sample resists bending through its shear springs (a bonded beam deflects like a
// shear beam; with rotation on it bends like an Euler-Bernoulli one). The bond breaks when
// K_bond |Δ_bond| >= strength, |Δ_bond| the length of (stretch, shear): in tension, shear or
// (as the formula reads) compression. The ordinary contact law acts beside it, as eq. 10.5 adds
// the two, and alone once the bond is broken.
PSTAC_HD BondForce bond_force(BondState& b, const BondEnds& e, double dt) {
  BondForce out;
  const BondFrame f = bond_frame(e);
  rotate_into_tangent_plane(b.shear, f.n);
  b.shear += f.vt * dt;
  out.stretch = f.d - b.length0;
  const double s2 = out.stretch * out.stretch, t2 = norm2(b.shear);
  const double k = b.stiffness;
  if (k * k * (s2 + t2) >= b.strength * b.strength) {
    out.broken = true;
    out.by_tension = out.stretch > 0.0 && s2 >= t2;
    return out;
  }
  out.force = f.n * (-k * out.stretch - b.damping * f.vn);
  add_shear_force(out, f, b.shear * (-k) - f.vt * b.damping);
  return out;
}

} // namespace pstac::dem
