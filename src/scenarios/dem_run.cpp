#include "scenarios/dem_run.hpp"

#include "core/error.hpp"
#include "core/progress.hpp"
#include "dem/gather.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint.hpp"
#include "io/provenance.hpp"
#include "io/snapshot.hpp"
#include "io/timeseries_csv.hpp"
#include "mesh/mesh_setup.hpp"
#include "parallel/partition.hpp"
#include "scenarios/dem_device.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

namespace pstac::scenarios {

namespace {

// The restart file ("" for none): it must exist and lie outside the run directory, which the
// run would overwrite.
std::string check_restart_source(const config::Config& cfg, const io::RunDirectory& dir) {
  const std::string restart = cfg.string("restart", "from");
  if (!restart.empty()) {
    const std::string at = cfg.where("restart", "from") + " = " + restart;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(restart, ec))
      throw CollectiveInputError(at + ": no such file");
    if (std::filesystem::equivalent(std::filesystem::path(restart).parent_path(), dir.root(), ec))
      throw CollectiveInputError(
          at + " is in the run directory [output] dir = " + dir.root().string() +
          ", which the restarted run would overwrite: give another [output] dir");
  }
  return restart;
}

// Columns of timeseries.csv: totals, then the force of every wall and the force and torque of
// every mesh body.
std::vector<io::Column> timeseries_columns(const config::Config& cfg, dem::Solver& solver) {
  std::vector<io::Column> cols = {{"time", "s"},           {"particles", ""},
                                  {"kinetic_energy", "J"}, {"rotational_energy", "J"},
                                  {"max_speed", "m/s"},    {"lost", ""}};
  for (const auto& name : cfg.instances("wall")) {
    cols.push_back({"wall_" + name + "_fx", "N"});
    cols.push_back({"wall_" + name + "_fy", "N"});
    cols.push_back({"wall_" + name + "_fz", "N"});
  }
  for (const mesh::MeshBody* m : mesh::mesh_bodies(solver))
    for (const char* c : {"fx", "fy", "fz", "tx", "ty", "tz"})
      cols.push_back({"mesh_" + m->name() + "_" + c, c[0] == 'f' ? "N" : "N m"});
  return cols;
}

} // namespace

DemRunResult run_dem(const config::Config& cfg, const RunContext& ctx, DemSetup& setup,
                     const io::RunDirectory& dir, io::Summary& summary,
                     const std::function<void()>& after_step) {
  dem::Solver& solver = *setup.solver;
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const bool root = rank == 0;

  // A restart is checked before anything is written: it must not overwrite its own source.
  const std::string restart = check_restart_source(cfg, dir);

  const double duration = setup.duration;
  const double dt = solver.settings().dt;
  const long total_steps = static_cast<long>(std::ceil(duration / dt - 1e-9));
  double ts_interval = cfg.real("output", "timeseries_interval");
  if (ts_interval <= 0.0) ts_interval = duration / 200.0;
  const double snap_interval = cfg.real("output", "snapshot_interval");
  const long ts_every = std::max(1L, static_cast<long>(std::llround(ts_interval / dt)));
  const long snap_every =
      snap_interval > 0.0 ? std::max(1L, static_cast<long>(std::llround(snap_interval / dt))) : 0;

  if (root && !ctx.quiet)
    std::printf("pstac: %s, dt = %.4g s (%.4g of the collision time %.4g s), %ld steps to "
                "t = %.4g s, output in %s\n",
                cfg.scenario().c_str(), dt, dt / setup.collision_time, setup.collision_time,
                total_steps, solver.time + duration, dir.root().c_str());

  const std::vector<io::Column> cols = timeseries_columns(cfg, solver);
  const std::vector<mesh::MeshBody*> meshes = mesh::mesh_bodies(solver);
  std::unique_ptr<io::TimeSeriesWriter> series;
  if (root) series = std::make_unique<io::TimeSeriesWriter>(dir.timeseries_csv(), cols);
  io::SnapshotWriter snapshots(dir, ctx.comm);

  // Set once the particles of t = 0 exist (below); null: the CPU solver steps them.
  std::unique_ptr<DeviceStepper> device;
  auto count = [&] {
    return device ? static_cast<std::int64_t>(device->size()) : solver.particle_count();
  };
  auto energies = [&] { return device ? device->energies() : solver.energies(); };
  auto max_speed = [&] { return device ? device->max_speed() : solver.max_speed(); };
  auto sample = [&] {
    const auto e = energies();
    const double vmax = max_speed();
    const auto wf = device ? device->wall_forces() : solver.wall_forces();
    for (mesh::MeshBody* m : meshes) m->reduce(ctx.comm);
    if (!root) return;
    std::vector<double> row = {solver.time,
                               static_cast<double>(count()),
                               e.translational,
                               e.rotational,
                               vmax,
                               static_cast<double>(device ? device->lost() : solver.lost())};
    for (const auto& f : wf) row.insert(row.end(), {f.x, f.y, f.z});
    for (const mesh::MeshBody* m : meshes) {
      const Vec3 &f = m->force(), &t = m->torque();
      row.insert(row.end(), {f.x, f.y, f.z, t.x, t.y, t.z});
    }
    series->append(row);
  };
  auto snapshot = [&] {
    const dem::ParticleStore owned = device ? device->particles() : dem::owned_particles(solver);
    snapshots.write(owned, owned.size(), solver.steps, solver.time);
    // Meshes at the particles' times, so ParaView shows both together.
    for (const mesh::MeshBody* m : meshes)
      snapshots.write_mesh(m->name(), m->mesh().vertices(), m->mesh().triangles(), solver.steps,
                           solver.time);
  };

  if (!restart.empty()) {
    io::read_checkpoint(solver, restart);
    if (root && !ctx.quiet)
      std::printf("pstac: restarted from %s at t = %.6g s (step %ld), %lld particles\n",
                  restart.c_str(), solver.time, solver.steps,
                  static_cast<long long>(solver.particle_count()));
  }
  const double ck_interval = cfg.real("output", "checkpoint_interval");
  const long ck_every =
      ck_interval > 0.0 ? std::max(1L, static_cast<long>(std::llround(ck_interval / dt))) : 0;
  const std::filesystem::path checkpoint = dir.root() / "checkpoint.h5";

  // A fresh solver runs `duration`; one that already ran (a scenario's later phase) runs
  // `duration` more; a restart runs to t = `duration` counted from the original start. The
  // end is a time: a restart with another time step counts its remaining steps at its own
  // step from the checkpoint's time (not from the checkpoint's step count).
  const long remaining =
      std::max(0L, static_cast<long>(std::ceil((duration - solver.time) / dt - 1e-9)));
  const long end_step = solver.steps + (restart.empty() ? total_steps : remaining);
  const double end_time = restart.empty() ? solver.time + duration : duration;
  Progress progress(root && !ctx.quiet, end_time, cfg.real("output", "progress_interval"));
  if (restart.empty()) solver.insert_due();
  // The backend is chosen once the particles of t = 0 exist: they are uploaded to the GPU.
  device = select_backend(setup.backend, solver, ctx.comm, root && !ctx.quiet);
  if (root) {
    io::write_text_atomic(dir.config_ini(), cfg.effective_ini());
    io::ProvenanceInput prov;
    prov.backend = device ? "cuda" : "cpu";
    prov.command_line = ctx.command_line;
    io::write_json_atomic(dir.provenance_json(), io::make_provenance(prov, ctx.comm));
  }
  // Lattice and random fills happen at their start time; say when one fell short.
  auto report_shortfall = [&] {
    for (const auto& ins : solver.inserters())
      if (ins.finished() && ins.shortfall() > 0 && root)
        std::fprintf(stderr,
                     "pstac: warning: [insert.%s] placed %ld of %ld particles (no free space "
                     "for the rest; random packing jams near a solid fraction of 0.3)\n",
                     ins.spec().name.c_str(), ins.requested() - ins.shortfall(), ins.requested());
  };
  report_shortfall();
  // On the GPU, steps run in stretches up to the next sample or snapshot (state stays there).
  auto advance = [&](long n) {
    if (device)
      device->step(n);
    else
      for (long k = 0; k < n; ++k) solver.step();
  };
  advance(1); // the first step builds lists and forces
  if (after_step) after_step();
  double particle_steps = static_cast<double>(count());
  sample();
  snapshot();
  long repartitions = 0;
  for (long s = solver.steps; s < end_step;) {
    long n = 1;
    if (device && !after_step) { // a per-step probe needs the state after every step
      n = std::min(end_step - s, ts_every - solver.steps % ts_every);
      if (snap_every > 0) n = std::min(n, snap_every - solver.steps % snap_every);
    }
    advance(n);
    if (after_step) after_step();
    s += n;
    if (!device && ck_every > 0 && solver.steps % ck_every == 0)
      io::write_checkpoint(solver, checkpoint);
    if (solver.balance().repartitions != repartitions) {
      repartitions = solver.balance().repartitions;
      if (root && !ctx.quiet)
        std::printf("pstac: load balance at step %ld: max/mean work per rank %.3f -> %.3f\n",
                    solver.steps, solver.balance().last_before, solver.balance().last_after);
    }
    particle_steps += static_cast<double>(count()) * n;
    if (solver.steps % ts_every == 0) sample();
    if (snap_every > 0 && solver.steps % snap_every == 0) snapshot();
    progress.update(solver.steps, solver.time, std::to_string(count()) + " particles");
  }
  if (solver.steps % ts_every != 0) sample();
  if (snap_every == 0 || solver.steps % snap_every != 0) snapshot();
  if (root) series->close();
  // Scenario post-processing (the pile's angle) reads the solver's particles.
  if (device) device->hand_back(solver);
  // The device hands back pair and wall springs (mesh springs of a single-rank GPU run stay
  // on the device: a checkpoint after it restarts those at zero).
  io::write_checkpoint(solver, checkpoint);
  for (const auto& ins : solver.inserters()) {
    summary.set("insert." + ins.spec().name + ".inserted", ins.inserted());
    summary.set("insert." + ins.spec().name + ".shortfall", ins.shortfall());
  }
  progress.finish(solver.steps, solver.time, std::to_string(count()) + " particles");

  DemRunResult res;
  res.wall_seconds = progress.elapsed();
  res.steps = solver.steps;
  res.particle_steps_per_second = particle_steps / std::max(res.wall_seconds, 1e-9);

  summary.set("scenario", cfg.scenario());
  summary.set("particles", count());
  summary.set("lost_particles", device ? device->lost() : solver.lost());
  summary.set("backend", device ? "cuda" : "cpu");
  summary.set("time_step_s", dt);
  summary.set("collision_time_s", setup.collision_time);
  summary.set("steps", solver.steps);
  summary.set("simulated_time_s", solver.time);
  summary.set("wall_time_s", res.wall_seconds);
  summary.set("neighbor_list_builds",
              device ? device->neighbor_builds() : solver.neighbor_builds());
  summary.set("particle_steps_per_second", res.particle_steps_per_second);
  // GPU runs: steps the host solver finished itself (pour batches, decomposed rebuilds).
  if (device) summary.set("device.host_steps", device->host_steps());
  int nranks = 1;
  MPI_Comm_size(ctx.comm, &nranks);
  summary.set("ranks", nranks);
  const dem::BalanceStats& bal = solver.balance();
  summary.set("decomposition.blocks", bal.blocks);
  summary.set("decomposition.method", nranks > 1 ? parallel::partition_method() : "none");
  summary.set("decomposition.imbalance", bal.imbalance);
  summary.set("decomposition.repartitions", bal.repartitions);
  summary.set("decomposition.last_imbalance_before", bal.last_before);
  summary.set("decomposition.last_imbalance_after", bal.last_after);
  // Communication: the slowest rank's time in ghost updates and collectives, ghost volume.
  const double comm_here = solver.comm_seconds();
  double comm_max = 0.0;
  MPI_Allreduce(&comm_here, &comm_max, 1, MPI_DOUBLE, MPI_MAX, ctx.comm);
  long halo_here = static_cast<long>(solver.halo_words_per_step()), halo_all = 0;
  long ghosts_here = static_cast<long>(solver.ghost_count()), ghosts_all = 0;
  long moved_here = solver.migrated(), moved_all = 0;
  MPI_Allreduce(&halo_here, &halo_all, 1, MPI_LONG, MPI_SUM, ctx.comm);
  MPI_Allreduce(&ghosts_here, &ghosts_all, 1, MPI_LONG, MPI_SUM, ctx.comm);
  MPI_Allreduce(&moved_here, &moved_all, 1, MPI_LONG, MPI_SUM, ctx.comm);
  summary.set("decomposition.comm_seconds_max_rank", comm_max);
  summary.set("decomposition.halo_doubles_per_step", halo_all);
  summary.set("decomposition.ghosts", ghosts_all);
  summary.set("decomposition.migrated_particles", moved_all);
  const auto e = energies();
  summary.set("final.kinetic_energy_J", e.translational);
  summary.set("final.max_speed_m_per_s", max_speed());
  return res;
}

} // namespace pstac::scenarios
