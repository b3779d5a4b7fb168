#include "scenarios/dem_run.hpp"

#include "core/error.hpp"
#include "core/progress.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/provenance.hpp"
#include "scenarios/dem_device.hpp"
#include "scenarios/dem_run_record.hpp"
#include "scenarios/restart_source.hpp"
#include "scenarios/work_ahead.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <memory>

namespace pstac::scenarios {

namespace {

// Steps between outputs, from the configured intervals (at least one; 0: never).
struct Cadence {
  long total_steps = 0, timeseries = 1, snapshots = 0, checkpoints = 0;
};

Cadence cadence_of(const config::Config& cfg, double duration, double dt) {
  auto every = [dt](double interval) {
    return interval > 0.0 ? std::max(1L, static_cast<long>(std::llround(interval / dt))) : 0L;
  };
  Cadence c;
  c.total_steps = static_cast<long>(std::ceil(duration / dt - 1e-9));
  const double ts = cfg.real("output", "timeseries_interval");
  c.timeseries = every(ts > 0.0 ? ts : duration / 200.0);
  if (c.timeseries == 0) c.timeseries = 1;
  c.snapshots = every(cfg.real("output", "snapshot_interval"));
  c.checkpoints = every(cfg.real("output", "checkpoint_interval"));
  return c;
}

// config.ini (the effective configuration) and provenance.json, once the backend is known.
void write_run_header(const config::Config& cfg, const RunContext& ctx, const io::RunDirectory& dir,
                      bool on_device) {
  io::write_text_atomic(dir.config_ini(), cfg.effective_ini());
  io::ProvenanceInput prov;
  prov.backend = on_device ? "cuda" : "cpu";
  prov.command_line = ctx.command_line;
  io::write_json_atomic(dir.provenance_json(), io::make_provenance(prov, ctx.comm));
}

// Lattice and random fills happen at their start time; says when one fell short (rank 0).
void report_shortfall(const dem::Solver& solver, bool root) {
  if (!root) return;
  for (const auto& ins : solver.inserters())
    if (ins.finished() && ins.shortfall() > 0)
      std::fprintf(stderr,
                   "pstac: warning: [insert.%s] placed %ld of %ld particles (no free space "
                   "for the rest; random packing jams near a solid fraction of 0.3)\n",
                   ins.spec().name.c_str(), ins.requested() - ins.shortfall(), ins.requested());
}

} // namespace

DemRunResult run_dem(const config::Config& cfg, const RunContext& ctx, DemSetup& setup,
                     const io::RunDirectory& dir, io::Summary& summary,
                     const std::function<void()>& after_step,
                     const std::function<bool(const RunState&)>& stop_when) {
  dem::Solver& solver = *setup.solver;
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const bool root = rank == 0;

  // A restart is checked before anything is written: it must not overwrite its own source.
  const std::string restart = check_restart_source(cfg, dir.root());
  const double duration = setup.duration;
  const double dt = solver.settings().dt;
  const Cadence every = cadence_of(cfg, duration, dt);
  if (root && !ctx.quiet) {
    // Without particles (meshes in a fluid alone) there is no collision time to compare with.
    const std::string of_collision =
        std::isfinite(setup.collision_time)
            ? fmt::format(" ({:.4g} of the collision time {:.4g} s)", dt / setup.collision_time,
                          setup.collision_time)
            : std::string(" (no particle pair)");
    std::printf("pstac: %s, dt = %.4g s%s, %ld steps to t = %.4g s, output in %s\n",
                cfg.scenario().c_str(), dt, of_collision.c_str(), every.total_steps,
                solver.time + duration, dir.root().c_str());
  }

  RunState state(solver);
  if (!restart.empty()) {
    read_restart(cfg, solver, restart);
    if (root && !ctx.quiet)
      std::printf("pstac: restarted from %s at t = %.6g s (step %ld), %lld particles\n",
                  restart.c_str(), solver.time, solver.steps,
                  static_cast<long long>(solver.particle_count()));
  }
  const std::filesystem::path checkpoint = dir.root() / "checkpoint.h5";

  // A fresh solver runs `duration`; one that already ran (a scenario's later phase) runs
  // `duration` more; a restart runs to t = `duration` counted from the original start. The
  // end is a time: a restart with another time step counts its remaining steps at its own
  // step from the checkpoint's time (not from the checkpoint's step count).
  const long remaining =
      std::max(0L, static_cast<long>(std::ceil((duration - solver.time) / dt - 1e-9)));
  const long end_step = solver.steps + (restart.empty() ? every.total_steps : remaining);
  const double end_time = restart.empty() ? solver.time + duration : duration;
  Progress progress(root && !ctx.quiet, end_time, cfg.real("output", "progress_interval"));
  if (restart.empty()) solver.insert_due();
  // The backend is chosen once the particles of t = 0 exist: they are uploaded to the GPU.
  const std::unique_ptr<DeviceStepper> device =
      select_backend(setup.backend, solver, ctx.comm, root && !ctx.quiet);
  state.use_device(device.get());
  // Only now, with the run known to start, are the earlier run's results replaced.
  RunRecorder recorder(cfg, dir, solver, ctx.comm);
  if (root) write_run_header(cfg, ctx, dir, device != nullptr);
  report_shortfall(solver, root);
  // On the GPU, steps run in stretches up to the next sample or snapshot (state stays there).
  auto advance = [&](long n) {
    // On the GPU the step that reaches the bonding time runs on the host, which bonds the
    // grains and hands them, bonds and all, back to the device.
    if (const long b = device ? steps_to_bonding(setup.bonds, solver, n) : 0; b > 0) {
      if (b > 1) device->step(b - 1);
      device->host_step([&] { bond_if_due(setup.bonds, solver, root && !ctx.quiet); });
      if (b < n) device->step(n - b);
    } else if (device)
      device->step(n);
    else
      for (long k = 0; k < n; ++k) {
        solver.step();
        bond_if_due(setup.bonds, solver, root && !ctx.quiet);
      }
    if (after_step) after_step();
  };
  advance(1); // the first step builds lists and forces
  double particle_steps = static_cast<double>(state.count());
  recorder.sample(state);
  recorder.snapshot(state);
  long repartitions = 0;
  bool stopped_early = false;
  for (long s = solver.steps; s < end_step;) {
    long n = 1;
    if (device && !after_step) { // a per-step probe needs the state after every step
      n = std::min(end_step - s, every.timeseries - solver.steps % every.timeseries);
      if (every.snapshots > 0) n = std::min(n, every.snapshots - solver.steps % every.snapshots);
    }
    advance(n);
    s += n;
    if (!device && every.checkpoints > 0 && solver.steps % every.checkpoints == 0)
      io::write_checkpoint(solver, checkpoint);
    if (solver.balance().repartitions != repartitions) {
      repartitions = solver.balance().repartitions;
      if (root && !ctx.quiet)
        std::printf("pstac: load balance at step %ld: max/mean work per rank %.3f -> %.3f\n",
                    solver.steps, solver.balance().last_before, solver.balance().last_after);
    }
    particle_steps += static_cast<double>(state.count()) * n;
    const bool sampled = solver.steps % every.timeseries == 0;
    if (sampled) recorder.sample(state);
    if (every.snapshots > 0 && solver.steps % every.snapshots == 0) recorder.snapshot(state);
    if (sampled && stop_when && stop_when(state)) {
      stopped_early = s < end_step;
      break;
    }
    if (progress.due())
      progress.update(solver.steps, solver.time, std::to_string(state.count()) + " particles",
                      particle_steps,
                      particle_steps_ahead(solver.inserters(), static_cast<double>(state.count()),
                                           solver.time, end_time, dt));
  }
  if (solver.steps % every.timeseries != 0) recorder.sample(state);
  if (every.snapshots == 0 || solver.steps % every.snapshots != 0) recorder.snapshot(state);
  recorder.close();
  // Scenario post-processing (the pile's angle) reads the solver's particles. The device hands
  // back pair and wall springs (mesh springs of a single-rank GPU run stay on the device: a
  // checkpoint after it restarts those at zero).
  if (device) device->hand_back(solver);
  io::write_checkpoint(solver, checkpoint);
  if (dem::BondSet* b = bond_set(solver)) {
    b->reduce(ctx.comm);
    summary.set("bonds.intact", b->counts().intact);
    summary.set("bonds.broken_tension", b->counts().broken_tension);
    summary.set("bonds.broken_shear", b->counts().broken_shear);
    if (root && !ctx.quiet)
      std::printf("pstac: bonds: %ld intact, %ld broken in tension, %ld in shear\n",
                  b->counts().intact, b->counts().broken_tension, b->counts().broken_shear);
  }
  for (const auto& ins : solver.inserters()) {
    summary.set("insert." + ins.spec().name + ".inserted", ins.inserted());
    summary.set("insert." + ins.spec().name + ".shortfall", ins.shortfall());
  }
  progress.finish(solver.steps, solver.time, std::to_string(state.count()) + " particles");

  DemRunResult res;
  res.wall_seconds = progress.elapsed();
  res.steps = solver.steps;
  res.stopped_early = stopped_early;
  res.particle_steps_per_second = particle_steps / std::max(res.wall_seconds, 1e-9);
  summarise_run(summary, cfg, setup, state, res.wall_seconds, res.particle_steps_per_second,
                ctx.comm);
  return res;
}

} // namespace pstac::scenarios
