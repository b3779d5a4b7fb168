#include "scenarios/dem_run.hpp"

#include "core/progress.hpp"
#include "io/atomic_file.hpp"
#include "io/provenance.hpp"
#include "io/snapshot.hpp"
#include "io/timeseries_csv.hpp"
#include "mesh/mesh_setup.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

namespace pstac::scenarios {

namespace {

// The owned particles gathered into their own store, because the snapshot writer takes the
// first n_owned entries of a store.
dem::ParticleStore owned_copy(const dem::Solver& s) {
  dem::ParticleStore out;
  const auto& P = s.particles;
  const auto& idx = s.owned_indices();
  out.reserve(idx.size());
  for (const std::int32_t i : idx) {
    out.gid.push_back(P.gid[i]);
    out.x.push_back(P.x[i]);
    out.v.push_back(P.v[i]);
    out.w.push_back(P.w[i]);
    out.f.push_back(P.f[i]);
    out.t.push_back(P.t[i]);
    out.radius.push_back(P.radius[i]);
    out.mass.push_back(P.mass[i]);
    out.inertia.push_back(P.inertia[i]);
    out.material.push_back(P.material[i]);
    out.flags.push_back(P.flags[i]);
  }
  return out;
}

} // namespace

DemRunResult run_dem(const config::Config& cfg, const RunContext& ctx, DemSetup& setup,
                     const io::RunDirectory& dir, io::Summary& summary,
                     const std::function<void()>& after_step) {
  dem::Solver& solver = *setup.solver;
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const bool root = rank == 0;

  if (root) {
    io::write_text_atomic(dir.config_ini(), cfg.effective_ini());
    io::ProvenanceInput prov;
    prov.backend = "cpu";
    prov.command_line = ctx.command_line;
    io::write_json_atomic(dir.provenance_json(), io::make_provenance(prov, ctx.comm));
  }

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

  std::vector<io::Column> cols = {{"time", "s"},           {"particles", ""},
                                  {"kinetic_energy", "J"}, {"rotational_energy", "J"},
                                  {"max_speed", "m/s"},    {"lost", ""}};
  for (const auto& name : cfg.instances("wall")) {
    cols.push_back({"wall_" + name + "_fx", "N"});
    cols.push_back({"wall_" + name + "_fy", "N"});
    cols.push_back({"wall_" + name + "_fz", "N"});
  }
  const std::vector<mesh::MeshBody*> meshes = mesh::mesh_bodies(solver);
  for (const mesh::MeshBody* m : meshes)
    for (const char* c : {"fx", "fy", "fz", "tx", "ty", "tz"})
      cols.push_back({"mesh_" + m->name() + "_" + c, c[0] == 'f' ? "N" : "N m"});
  std::unique_ptr<io::TimeSeriesWriter> series;
  if (root) series = std::make_unique<io::TimeSeriesWriter>(dir.timeseries_csv(), cols);
  io::SnapshotWriter snapshots(dir, ctx.comm);

  auto sample = [&] {
    const auto e = solver.energies();
    const double vmax = solver.max_speed();
    const auto wf = solver.wall_forces();
    for (mesh::MeshBody* m : meshes) m->reduce(ctx.comm);
    if (!root) return;
    std::vector<double> row = {solver.time,
                               static_cast<double>(solver.particles.size()),
                               e.translational,
                               e.rotational,
                               vmax,
                               static_cast<double>(solver.lost())};
    for (const auto& f : wf) row.insert(row.end(), {f.x, f.y, f.z});
    for (const mesh::MeshBody* m : meshes) {
      const Vec3 &f = m->force(), &t = m->torque();
      row.insert(row.end(), {f.x, f.y, f.z, t.x, t.y, t.z});
    }
    series->append(row);
  };
  auto snapshot = [&] {
    const dem::ParticleStore owned = owned_copy(solver);
    snapshots.write(owned, owned.size(), solver.steps, solver.time);
    // Meshes at the particles' times, so ParaView shows both together.
    for (const mesh::MeshBody* m : meshes)
      snapshots.write_mesh(m->name(), m->mesh().vertices(), m->mesh().triangles(), solver.steps,
                           solver.time);
  };

  Progress progress(root && !ctx.quiet, solver.time + duration,
                    cfg.real("output", "progress_interval"));
  solver.insert_due();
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
  solver.step(); // the first step builds lists and forces
  if (after_step) after_step();
  double particle_steps = static_cast<double>(solver.particles.size());
  sample();
  snapshot();
  for (long s = 1; s < total_steps; ++s) {
    solver.step();
    if (after_step) after_step();
    particle_steps += static_cast<double>(solver.particles.size());
    if (solver.steps % ts_every == 0) sample();
    if (snap_every > 0 && solver.steps % snap_every == 0) snapshot();
    progress.update(solver.steps, solver.time,
                    std::to_string(solver.particles.size()) + " particles");
  }
  if (solver.steps % ts_every != 0) sample();
  if (snap_every == 0 || solver.steps % snap_every != 0) snapshot();
  if (root) series->close();
  for (const auto& ins : solver.inserters()) {
    summary.set("insert." + ins.spec().name + ".inserted", ins.inserted());
    summary.set("insert." + ins.spec().name + ".shortfall", ins.shortfall());
  }
  progress.finish(solver.steps, solver.time,
                  std::to_string(solver.particles.size()) + " particles");

  DemRunResult res;
  res.wall_seconds = progress.elapsed();
  res.steps = solver.steps;
  res.particle_steps_per_second = particle_steps / std::max(res.wall_seconds, 1e-9);

  summary.set("scenario", cfg.scenario());
  summary.set("particles", solver.particles.size());
  summary.set("lost_particles", solver.lost());
  summary.set("time_step_s", dt);
  summary.set("collision_time_s", setup.collision_time);
  summary.set("steps", solver.steps);
  summary.set("simulated_time_s", solver.time);
  summary.set("wall_time_s", res.wall_seconds);
  summary.set("neighbor_list_builds", solver.neighbor_builds());
  summary.set("particle_steps_per_second", res.particle_steps_per_second);
  int nranks = 1;
  MPI_Comm_size(ctx.comm, &nranks);
  summary.set("ranks", nranks);
  const auto e = solver.energies();
  summary.set("final.kinetic_energy_J", e.translational);
  summary.set("final.max_speed_m_per_s", solver.max_speed());
  return res;
}

} // namespace pstac::scenarios
