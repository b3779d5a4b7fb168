// FluidCoupling: unresolved particle-fluid coupling (drag, pressure gradient, reaction) as a force
// contributor.
#pragma once

#include "cfd/flow_solver.hpp"
#include "dem/force_contributor.hpp"

#include <string>
#include <vector>

namespace pstac::coupling {

enum class DragLaw { SchillerNaumann, DiFelice, Gidaspow };

struct CouplingSettings {
  DragLaw drag = DragLaw::DiFelice;
  double density = 1000.0; // fluid, kg/m^3
  double viscosity = 1e-3; // dynamic, Pa s
  bool two_way = true;     // the drag's reaction on the fluid
  // The fluid fraction in the fluid's continuity (div(eps u) = -d eps/dt) and in the reaction
  // per fluid mass; false: a clear fluid (eps = 1 there), the drag law alone sees eps.
  bool volume_averaged = true;
  // Floor of the fluid fraction the drag law sees (Di Felice's eps^(1-chi) grows without bound
  // as eps falls; a cell cannot be emptier than a packed bed).
  double min_fluid_fraction = 0.2;
};

// Unresolved coupling, model A of Zhou et al. (2010, set I), for the interstitial velocity u:
// - on each particle the drag of the chosen law, with the fluid velocity and fluid fraction of
//   its position (gathered with the deposition's tent), and the pressure-gradient force
//   -V grad p (with gravity in the fluid it holds the buoyancy);
// - on the fluid, the drag's reaction f spread by the same tent onto the faces, as the mean of
//   the DEM steps since the last fluid step (sub-cycling), per fluid mass eps rho;
// - the fluid's continuity volume-averaged, div(eps u) = -d eps/dt (the projection solves
//   div(eps grad phi)); its momentum du/dt + div(u u) = -grad p / rho + nu lap u + g - f /
//   (eps rho): model A divided by eps, with two simplifications where eps varies: the viscous
//   term nu lap u for (1/eps) div(eps nu grad u), and the conservative convection div(u u),
//   which differs from u.grad u by u div u (zero in a uniform fixed bed).
// volume_averaged = false keeps a clear fluid (eps = 1 outside the drag law): a dilute limit.
// The fields are refreshed once per fluid step (update_fields, after_fluid_step); in between,
// each DEM step sees the fluid frozen.
class FluidCoupling : public dem::ForceContributor {
public:
  FluidCoupling(cfd::FlowSolver& flow, const CouplingSettings& settings);

  std::string name() const override { return "fluid"; }
  void advance(double, double) override {}
  void on_rebuild(const dem::ParticleStore&) override {}
  void add_forces(dem::ParticleStore& p, const std::vector<std::int32_t>& owned,
                  double dt) override;
  void reduce(MPI_Comm comm) override;

  // While inactive the particles feel no fluid (a bed settling dry before the flow starts).
  void set_active(bool on) { active_ = on; }
  bool active() const { return active_; }

  // Before a fluid step (collective): the solid fraction of the owned particles, and the
  // reaction of the drag since the last call as the fluid's body force.
  void update_fields(const dem::ParticleStore& p, const std::vector<std::int32_t>& owned);
  // After a fluid step (collective): the pressure gradient the particles see.
  void after_fluid_step();

  // Sums over all particles of the last force evaluation (after reduce()).
  Vec3 drag_force() const { return drag_; }
  Vec3 pressure_force() const { return pressure_; }
  // The fastest rate at which the reaction relaxes the fluid onto the particles in a cell,
  // sum(|drag| / |slip|) / (eps rho V), at the last update_fields (all ranks; 1/s): the
  // explicit reaction needs fluid steps shorter than its inverse.
  double max_drag_rate() const { return max_rate_; }
  // Largest cell solid fraction at the last update_fields (all ranks).
  double max_solid_fraction() const { return max_solid_; }
  const std::vector<cfd::PatchArray>& solid_fraction() const { return solid_; }
  const CouplingSettings& settings() const { return settings_; }

private:
  cfd::FlowSolver& flow_;
  CouplingSettings settings_;
  std::vector<cfd::PatchArray> solid_; // solid fraction at the centres, ghosts filled
  cfd::VelocityParts grad_p_;          // kinematic pressure gradient on the faces, ghosts filled
  cfd::VelocityParts impulse_;         // -drag dt / density, spread since the last fluid step
  double impulse_time_ = 0.0;
  std::vector<cfd::PatchArray> drag_coef_; // |drag| / |slip| dt, spread since the last update
  double max_rate_ = 0.0;
  Vec3 drag_, pressure_;
  double max_solid_ = 0.0;
  bool active_ = true;
};

} // namespace pstac::coupling
