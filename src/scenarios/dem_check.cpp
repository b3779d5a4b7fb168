#include "scenarios/dem_check.hpp"

#include "mesh/mesh_setup.hpp"
#include "scenarios/dem_setup.hpp"
#include "scenarios/restart_source.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>

namespace pstac::scenarios {

int check_dem(const config::Config& cfg, const RunContext& ctx,
              const std::vector<std::string>& body_materials) {
  DemSetup setup = build_dem(cfg, ctx.comm, body_materials);
  dem::Solver& solver = *setup.solver;
  const std::string restart = check_restart_source(cfg, cfg.string("output", "dir"));
  if (restart.empty())
    solver.insert_due();
  else
    read_restart(cfg, solver, restart);
  long to_come = 0;
  for (const auto& ins : solver.inserters())
    if (ins.spec().mode == dem::InsertSpec::Mode::Pour)
      to_come += ins.spec().count - ins.inserted();
  const double dt = solver.settings().dt;
  const double end = restart.empty() ? setup.duration : setup.duration - solver.time;
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  if (rank == 0) {
    // The rheometer sets its phases' durations itself: no step count then.
    const std::string steps =
        setup.duration > 0.0
            ? fmt::format(", {:.0f} steps to t = {:.4g} s",
                          std::ceil(std::max(0.0, end) / dt - 1e-9), setup.duration)
            : "";
    const std::string pour = to_come > 0 ? fmt::format(", {} more to pour", to_come) : "";
    std::printf("pstac: check: dt = %.4g s (%.3g of the collision time %.4g s)%s; %lld particles "
                "at t = %.4g s%s, %zu walls, %zu meshes; nothing written\n",
                dt, dt / setup.collision_time, setup.collision_time, steps.c_str(),
                static_cast<long long>(solver.particle_count()), solver.time, pour.c_str(),
                solver.walls().size(), mesh::mesh_bodies(solver).size());
  }
  return 0;
}

} // namespace pstac::scenarios
