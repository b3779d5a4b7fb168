// FluidCoupling: unresolved particle-fluid coupling (drag, pressure gradient, reaction) as a force
// contributor.
#pragma once

#include "cfd/flow_solver.hpp"
#include "dem/force_contributor.hpp"

#include <string>
#include <vector>

namespace pstac::coupling {

enum class DragLaw { SchillerNaumann, DiFelice };

struct CouplingSettings {
  DragLaw drag = DragLaw::DiFelice;
  double density = 1000.0; // fluid, kg/m^3
  double viscosity = 1e-3; // dynamic, Pa s
  bool two_way = true;     // the drag's reaction on the fluid
  // Floor of the fluid fraction the drag law sees (Di Felice's eps^(1-chi) grows without bound
  // as eps falls; a cell cannot be emptier than a packed bed).
  double min_fluid_fraction = 0.2;
};

// Unresolved coupling, model A of Zhou et al. (2010, set I) in its dilute form:
// - on each particle the drag of the chosen law, with the fluid velocity and fluid fraction of
//   its position (gathered with the deposition's tent), and the pressure-gradient force
//   -V grad p (with gravity in the fluid it holds the buoyancy);
// - on the fluid, the drag's reaction spread by the same tent onto the faces, as the mean
//   force per mass of the DEM steps since the last fluid step (sub-cycling);
// - the fluid's own equations are those of a clear fluid (eps = 1 in the time derivative,
//   convection, viscous term and continuity): the VANS eps terms are not in the fluid solver
//   yet, which limits it to dilute suspensions and fixed beds of uniform fraction.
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

  // Before a fluid step (collective): the solid fraction of the owned particles, and the
  // reaction of the drag since the last call as the fluid's body force.
  void update_fields(const dem::ParticleStore& p, const std::vector<std::int32_t>& owned);
  // After a fluid step (collective): the pressure gradient the particles see.
  void after_fluid_step();

  // Sums over all particles of the last force evaluation (after reduce()).
  Vec3 drag_force() const { return drag_; }
  Vec3 pressure_force() const { return pressure_; }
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
  Vec3 drag_, pressure_;
  double max_solid_ = 0.0;
};

} // namespace pstac::coupling
