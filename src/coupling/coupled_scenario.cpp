// Scenario "coupled": particles in a fluid, coupled both ways (unresolved CFD-DEM) on one
// decomposition: the DEM steps sub-cycle inside each fluid step.
#include "core/error.hpp"
#include "coupling/coupled_fluid.hpp"
#include "coupling/registration.hpp"
#include "scenarios/dem_run.hpp"
#include "scenarios/dem_setup.hpp"
#include "scenarios/registry.hpp"
#include "scenarios/run_fluid.hpp"

#include <cstdio>
#include <memory>

namespace pstac::coupling {

namespace {

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "coupled";
  s.help = "Particles in an incompressible fluid, coupled both ways (unresolved CFD-DEM: drag, "
           "pressure gradient, the reaction on the fluid), DEM steps sub-cycled in each fluid "
           "step.";
  scenarios::add_dem_schema(s);
  add_coupling_schema(s, true);
  return s;
}

const config::Schema& coupled_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

// Phases: check, layout (the particles' blocks become the fluid's patches), fluid set-up, the
// shared time loop (run_dem, a fluid step every dem_steps DEM steps), summary.
int coupled_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  // Meshes in the fluid may make a run without particles (the fluid moves them alone).
  scenarios::DemSetup setup =
      scenarios::build_dem(cfg, ctx.comm, {}, !cfg.string("coupling", "immersed").empty());
  CoupledFluid fluid(cfg, ctx, setup);
  io::RunDirectory dir(cfg.string("output", "dir"), ctx.comm);
  fluid.open(dir);
  io::Summary summary;
  const scenarios::DemRunResult run =
      scenarios::run_dem(cfg, ctx, setup, dir, summary, [&] { fluid.after_dem_step(); });
  fluid.close(summary);
  const dem::Solver& solver = *setup.solver;
  const Vec3 v = mean_particle_velocity(solver);
  if (dir.is_root()) {
    summary.write(dir.summary_json());
    if (!ctx.nested)
      std::printf("pstac: coupled: %ld fluid steps, mean particle velocity (%.4g, %.4g, %.4g) "
                  "m/s at t = %.4g s, %.1f s wall; results in %s\n",
                  fluid.fluid_steps(), v.x, v.y, v.z, solver.time, run.wall_seconds,
                  dir.root().c_str());
  }
  return 0;
}

// The fluid beside another particle scenario (drilling, fluid = coupled).
void add_optional_schema(config::Schema& s) {
  add_coupling_schema(s, false);
}

std::unique_ptr<scenarios::RunFluid> make_fluid(const config::Config& cfg,
                                                const scenarios::RunContext& ctx,
                                                scenarios::DemSetup& setup) {
  return std::make_unique<CoupledFluid>(cfg, ctx, setup);
}

} // namespace

void register_coupled() {
  scenarios::set_fluid_plugin({&add_optional_schema, &make_fluid});
  scenarios::add_scenario({"coupled",
                           "particles in a fluid, coupled both ways (unresolved CFD-DEM: drag, "
                           "pressure gradient, reaction; DEM sub-cycled in the fluid step)",
                           &coupled_schema, &coupled_run});
}

} // namespace pstac::coupling
