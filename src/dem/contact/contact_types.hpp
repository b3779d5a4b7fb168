// Plain structs shared by every contact law: pair parameters, per-contact input, history, output.
#pragma once

#include "core/vec3.hpp"

namespace pstac::dem {

enum class NormalLaw : int { Linear = 0, Hertz = 1 };
enum class TangentialLaw : int { Slider = 0, History = 1, MicroSlip = 2 };
enum class RollingLaw : int { None = 0, ConstantTorque = 1, ElasticPlastic = 2 };
enum class CohesionLaw : int { None = 0, Sjkr = 1, PullOff = 2 };

// Parameters of one material pair (particle-particle or particle-wall), in SI.
// Plain data so that it can be copied to the GPU as is.
struct PairParams {
  NormalLaw normal = NormalLaw::Linear;
  TangentialLaw tangential = TangentialLaw::Slider;
  RollingLaw rolling = RollingLaw::None;
  CohesionLaw cohesion = CohesionLaw::None;

  // Linear normal (eq. 6.1): Kn = m_eq (V_max / Δ_max)^2 with Δ_max = delta_max_ratio · φ,
  // φ = r_i + r_j (the pair's mean diameter), unless kn_fixed > 0 gives Kn directly.
  double v_max = 0.02;
  double delta_max_ratio = 0.005;
  double kn_fixed = 0.0;
  // Damping ratio from restitution (eq. 6.2): βn = 2 ζ sqrt(Kn m_eq),
  // ζ = -ln ε / sqrt(π² + ln² ε).
  double restitution = 0.6;
  double damping_ratio = 0.0; // ζ, derived from restitution by finalize_pair_params()

  // Hertz normal: E*, G* of the pair and the dimensionless Tsuji damping coefficient α
  // (Fn = K δ^{3/2} + α sqrt(m_eq K) δ^{1/4} dδ/dt, K = 4/3 E* sqrt(R*)), matched to
  // restitution by finalize_pair_params() (see hertz_restitution.hpp).
  double e_star = 0.0;
  double g_star = 0.0;
  double hertz_damping = 0.0;

  // Coulomb friction coefficient (slider and history laws).
  double friction = 0.3;
  // Tangential spring of the history law: kt = kt_ratio · Kn for the linear normal law,
  // Mindlin's no-slip 8 G* sqrt(R* δ) for Hertz; its dashpot is gt_ratio times the normal
  // dashpot coefficient at this overlap (both normal laws).
  double kt_ratio = 2.0 / 7.0;
  double gt_ratio = 0.0;

  // Rolling resistance: coefficient μ_r (torque limit μ_r R* |Fn|), spring stiffness factor
  // and viscous damping ratio of the elastic-plastic law.
  double rolling_friction = 0.0;
  double rolling_stiffness_factor = 2.25;
  double rolling_damping_ratio = 0.0;

  // Cohesion: SJKR energy density (J/m^3, force = k · contact area) and pull-off work of
  // adhesion W (J/m^2) with pull-off coefficient (1.5 JKR, 2 DMT): F = c π W R*.
  double cohesion_energy_density = 0.0;
  double work_of_adhesion = 0.0;
  double pulloff_coefficient = 1.5;

  // True once a [contact.A.B] section has set this pair. The laws ignore it; the solver
  // must refuse to compute a contact between two materials whose pair is not defined.
  bool defined = false;
};

// Geometry and kinematics of one contact as seen from particle i.
struct ContactInput {
  Vec3 n;         // unit normal from the partner (j or wall) towards i
  double overlap; // δ > 0 when touching (m)
  double r_i;     // radius of i
  double r_j;     // radius of j; <= 0 means a wall (infinite radius)
  double m_i;     // mass of i
  double m_j;     // mass of j; <= 0 means a wall (infinite mass)
  Vec3 v_rel;     // velocity of i's contact point relative to j's (m/s)
  Vec3 w_rel;     // ω_i - ω_j (rad/s), for rolling resistance
  double dt;      // time step, for history integration
};

// Per-contact state that survives between steps (keyed by the pair of global ids). Must be
// zero when a contact starts and be dropped when it ends; only the tangential springs
// (history, micro-slip) and the elastic-plastic rolling law read or write it (the thesis
// model leaves it alone).
struct ContactHistory {
  Vec3 tangential; // history law: accumulated tangential displacement ξ (m);
                   // micro-slip law: the elastic tangential force on i (N)
  Vec3 rolling;    // accumulated rolling spring torque (N m)
  Vec3 microslip;  // micro-slip branch: origin force (N), branch code, previous limit (N)
};

// Whether a pair's tangential law keeps a spring in the contact history.
PSTAC_HD bool has_tangential_spring(TangentialLaw law) {
  return law == TangentialLaw::History || law == TangentialLaw::MicroSlip;
}

// Result of a normal law at one overlap.
struct NormalResult {
  double force;     // signed magnitude along n (positive pushes i away), without cohesion
  double stiffness; // dFn/dδ at this overlap, used by tangential and rolling springs
  double damping;   // coefficient multiplying the normal approach speed
};

// Force and torque on i (the partner receives the opposite force; torques differ by lever).
// torque_t is the torque of the tangential force about i's centre; the partner j feels
// (a_j / a_i) · torque_t (a = centre-to-contact-point distance). torque_r is the rolling
// resistance torque on i; j feels -torque_r.
struct ContactOutput {
  Vec3 force;
  Vec3 torque_t;
  Vec3 torque_r;
  double normal_force = 0.0; // signed magnitude of the normal part (positive = repulsive),
                             // cohesion included
  bool sliding = false;      // tangential force at its Coulomb limit this step
};

} // namespace pstac::dem
