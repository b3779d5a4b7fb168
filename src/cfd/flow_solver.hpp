// FlowSolver: Chorin's projection on the MAC grid, one explicit step at a time, on all ranks.
#pragma once

#include "cfd/direct_forcing.hpp"
#include "cfd/fluid_halo.hpp"
#include "cfd/momentum.hpp"
#include "cfd/pressure_solver.hpp"

#include <memory>

namespace pstac::cfd {

struct FlowSettings {
  MomentumParams momentum;
  double safety = 0.5; // share of the stability limit taken as the time step
  double rtol = 1e-8;  // pressure solve's relative tolerance
  std::string petsc_options;
  Vec3 initial_velocity;      // uniform start (the boundary conditions are imposed on it)
  int forcing_iterations = 1; // direct-forcing passes per step (immersed bodies)
  double density = 1.0;       // kg/m^3: the bodies' loads in newtons (force-controlled motions)
  // Explicit momentum terms: forward Euler, Adams-Bashforth 2, or each step the one whose
  // stability limit allows the longer step (viscous-bound grids favour Euler, AB2 lifts
  // Euler's 2 nu / |u|^2 bound of central convection).
  enum class Scheme { Euler, AB2, Auto } scheme = Scheme::Auto;
};

struct StepStats {
  SolveStats solve;
  double change = 0.0;     // max |u(n+1) - u(n)| over the faces the correction sets, all ranks
  double divergence = 0.0; // after the correction (see max_divergence)
};

// Per step: tentative velocity F (momentum.hpp) from u with its ghosts filled, F's halo, the
// immersed bodies' direct forcing (direct_forcing.hpp), the pressure Poisson equation (the
// kinematic pressure p / rho), p's halo and boundary ghosts, the correction u = F - dt grad p, then
// u's halo and boundary ghosts again, so that between steps every ghost holds what outputs and
// probes read.
class FlowSolver {
public:
  FlowSolver(const FluidLayout& layout, const Boundaries& bc, const FlowSettings& settings);

  // The explicit scheme's limit times the safety factor: advective 1 / sum(|u_a| / h_a) and
  // viscous 1 / (2 nu sum 1/h^2) (half that under AB2), and under forward Euler also central
  // convection's 2 nu / |u|^2 (under Auto, the larger of the two schemes'); collective.
  double stable_dt() const;
  StepStats step(double dt);

  double time() const { return time_; }
  // Sets the clock of a fluid that starts later than the run it is part of (a coupled run's
  // [coupling] start_time), so that its records and moving bodies keep the run's time.
  void start_clock_at(double t) { time_ = t; }
  long steps() const { return steps_; }
  const FluidLayout& layout() const { return layout_; }
  const Boundaries& boundaries() const { return bc_; }
  const VelocityParts& velocity() const { return u_; }
  // Immersed bodies (moved rigidly every step by their velocity and angular velocity) and
  // the loads of the last step on them, per unit density.
  void set_bodies(std::vector<ImmersedBody> bodies);
  const std::vector<ImmersedBody>& bodies() const { return bodies_; }
  // One body, to be re-posed by its owner between steps (a coupled run's meshes).
  ImmersedBody& body(std::size_t b);
  const std::vector<BodyLoad>& body_loads() const { return loads_; }
  // Largest relative change of cell width within the kernel's reach of a marker.
  double body_width_variation() const { return forcing_.width_variation_near(bodies_); }
  const std::vector<PatchArray>& kinematic_pressure() const { return p_; }
  // The body force per mass on the faces that the following steps add to the momentum (the
  // particles' reaction in a coupled run): zero until set; owned faces count, ghosts not.
  VelocityParts& body_force();
  // A coupled run's fluid fraction eps (cell centres, ghosts filled), `dt` after the last
  // call's (0: the first): from now on the projection makes div(eps u) = -d eps/dt (the
  // volume-averaged continuity; d eps/dt over the last interval), with the pressure equation
  // -div(eps grad phi) reassembled for these eps. The momentum step keeps the clear fluid's
  // form (see coupling/fluid_coupling.hpp).
  void set_fluid_fraction(const std::vector<PatchArray>& eps, double dt);
  // eps on the faces (empty before set_fluid_fraction).
  const VelocityParts& face_fluid_fraction() const { return eps_face_; }
  const FaceHalos& face_halos() const { return face_halo_; }
  const FluidHalo& centre_halo() const { return *centre_halo_; }
  std::string solver_method() const { return solver_->method(); }
  long ab2_steps() const { return ab2_steps_; } // steps taken with AB2 so far
  // Kinetic energy per density, 0.5 sum |u|^2 dV over the domain (centre-averaged); collective.
  double kinetic_energy() const;

private:
  void fill_velocity_ghosts(VelocityParts& u) const;

  const FluidLayout& layout_;
  Boundaries bc_;
  FlowSettings settings_;
  FaceHalos face_halo_;
  std::unique_ptr<FluidHalo> centre_halo_;
  DirectForcing forcing_;
  std::vector<ImmersedBody> bodies_;
  std::vector<BodyLoad> loads_;
  VelocityParts u_, f_, rate_, body_;
  std::vector<PatchArray> number_;        // global cell numbers, ghosts filled
  std::vector<PatchArray> eps_, deps_dt_; // fluid fraction and its rate (coupled runs)
  VelocityParts eps_face_;
  double prev_eps_dt_ = 0.0;
  double prev_dt_ = 0.0;
  long ab2_steps_ = 0;
  struct Limits {
    double euler, ab2;
  };
  Limits limits() const;        // stable steps of both schemes, without the safety factor
  Limits limits_{};             // of the current velocity (computed once per step)
  std::vector<PatchArray> p_;   // kinematic pressure (p / density), ghosts included
  std::vector<PatchArray> phi_; // its increment over the last step (the Poisson solution)
  std::vector<double> phi_owned_;
  std::unique_ptr<PressureSolver> solver_;
  double time_ = 0.0;
  long steps_ = 0;
};

} // namespace pstac::cfd
