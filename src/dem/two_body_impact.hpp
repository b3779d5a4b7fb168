// Two-body impacts: one sphere against a plane or a second sphere, stepped with the solver's
// velocity-Verlet kick/drift and contact_force() (no gravity, no neighbour search).
#pragma once

#include "core/vec3.hpp"
#include "dem/contact/contact_types.hpp"

#include <vector>

namespace pstac::dem {

// A body of a two-body impact. The target is a plane z = 0 (normal +z) when radius <= 0.
struct ImpactBody {
  double radius = 0.0; // <= 0: the rigid plane z = 0
  double mass = 0.0;
  Vec3 x, v, w;
  bool free = true; // false: held fixed (counts as infinite mass in the contact)
};

struct ImpactSample {
  double t, overlap, force; // time since first touch, overlap, net normal force
};

struct ImpactSettings {
  double dt = 0.0;
  double t_max = 0.0;   // stop here if the bodies have not separated
  bool rotation = true; // integrate the spins (off: the thesis model's translation only)
  bool keep_samples = false;
};

struct ImpactTrace {
  ImpactBody i, j; // after separation (or at t_max)
  Vec3 n0;         // contact normal (from j to i) at first touch
  bool touched = false;
  bool separated = false;
  double contact_time = 0.0; // from the interpolated first touch to the interpolated release
  double force_peak = 0.0;   // largest net normal force
  std::vector<ImpactSample> samples;
};

// Steps sphere i against target j (a plane when j.radius <= 0) until they separate or t_max.
// Solid-sphere inertia. The contact history is zeroed at first touch.
ImpactTrace integrate_impact(const PairParams& p, ImpactBody i, ImpactBody j,
                             const ImpactSettings& s);

// Undamped contact time of a normal impact at relative normal speed v_n: Hertz closed form
// 2.9432 δ_max / v_n, or π / ω0 for the linear law (its stiffness from eq. 6.1 or kn).
double undamped_contact_time(const PairParams& p, double r_i, double m_i, double r_j, double m_j,
                             double v_n);

} // namespace pstac::dem
