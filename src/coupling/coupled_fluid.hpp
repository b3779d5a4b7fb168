// CoupledFluid: a fluid coupled both ways to a DEM run's particles on the run's decomposition.
#pragma once

#include "core/config/config.hpp"
#include "core/config/schema.hpp"
#include "io/run_directory.hpp"
#include "io/summary_json.hpp"
#include "scenarios/dem_setup.hpp"
#include "scenarios/registry.hpp"
#include "scenarios/run_fluid.hpp"

#include <memory>

namespace pstac::coupling {

// The [coupling] section and the fluid's ([grid], [fluid], [boundary], [cfd], [point.*], ...)
// in a scenario's schema. required: [grid] must be given (scenario coupled); otherwise the
// fluid's sections are optional (a scenario that runs dry unless asked for the fluid).
void add_coupling_schema(config::Schema& s, bool required);

// Mean velocity of all particles (zero when there are none); collective.
Vec3 mean_particle_velocity(const dem::Solver& solver);

// Unresolved CFD-DEM around a DEM run (src/coupling/fluid_coupling.hpp states the model): the
// fluid's patches are the particles' blocks, one fluid step per [coupling] dem_steps DEM
// steps, from [coupling] start_time on; with [coupling] immersed, the run's meshes in the fluid
// too (coupling/immersed_meshes.hpp). Usage: construct after the DEM set-up and before
// anything is written, open() once the run directory exists, after_dem_step() after every DEM
// step (run_dem's after_step), close() at the end. All collective.
class CoupledFluid final : public scenarios::RunFluid {
public:
  // Reads and checks the fluid's sections against the run (a clear error for what a coupled
  // run cannot take), lays the fluid out on the particles' blocks (fixing them) and adds the
  // coupling's forces to the solver; setup.backend becomes "cpu".
  CoupledFluid(const config::Config& cfg, const scenarios::RunContext& ctx,
               scenarios::DemSetup& setup);
  ~CoupledFluid() override;
  CoupledFluid(const CoupledFluid&) = delete;
  CoupledFluid& operator=(const CoupledFluid&) = delete;

  // coupling.csv and the fluid snapshots in `dir`, a line on the console, and the first fluid
  // step when the fluid starts at once.
  void open(const io::RunDirectory& dir) override;
  void after_dem_step() override;
  // The last fluid fields, coupling.csv closed, coupling.* in the summary.
  void close(io::Summary& summary) override;
  long fluid_steps() const;

private:
  struct State;
  std::unique_ptr<State> s_;
};

} // namespace pstac::coupling
