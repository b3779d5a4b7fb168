#include "scenarios/dem_run_record.hpp"

#include "dem/gather.hpp"
#include "mesh/mesh_setup.hpp"
#include "parallel/gather.hpp"
#include "parallel/partition.hpp"

namespace pstac::scenarios {

std::int64_t RunState::count() const {
  return device_ ? static_cast<std::int64_t>(device_->size()) : solver_.particle_count();
}
dem::Solver::Energies RunState::energies() const {
  return device_ ? device_->energies() : solver_.energies();
}
double RunState::max_speed() const {
  return device_ ? device_->max_speed() : solver_.max_speed();
}
long RunState::lost() const {
  return device_ ? device_->lost() : solver_.lost();
}
long RunState::neighbor_builds() const {
  return device_ ? device_->neighbor_builds() : solver_.neighbor_builds();
}
std::vector<Vec3> RunState::wall_forces() const {
  return device_ ? device_->wall_forces() : solver_.wall_forces();
}
dem::ParticleStore RunState::owned() const {
  return device_ ? device_->particles() : dem::owned_particles(solver_);
}

namespace {

// Columns of timeseries.csv: totals, then the force of every wall and the force and torque of
// every mesh body.
std::vector<io::Column> timeseries_columns(const config::Config& cfg,
                                           const std::vector<mesh::MeshBody*>& meshes, bool bonds) {
  std::vector<io::Column> cols = {{"time", "s"},           {"particles", ""},
                                  {"kinetic_energy", "J"}, {"rotational_energy", "J"},
                                  {"max_speed", "m/s"},    {"lost", ""}};
  for (const auto& name : cfg.instances("wall")) {
    cols.push_back({"wall_" + name + "_fx", "N"});
    cols.push_back({"wall_" + name + "_fy", "N"});
    cols.push_back({"wall_" + name + "_fz", "N"});
  }
  for (const mesh::MeshBody* m : meshes)
    for (const char* c : {"fx", "fy", "fz", "tx", "ty", "tz"})
      cols.push_back({"mesh_" + m->name() + "_" + c, c[0] == 'f' ? "N" : "N m"});
  if (bonds)
    for (const char* c : {"bonds_intact", "bonds_broken_tension", "bonds_broken_shear"})
      cols.push_back({c, ""});
  return cols;
}

int rank_of(MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  return rank;
}

} // namespace

RunRecorder::RunRecorder(const config::Config& cfg, const io::RunDirectory& dir,
                         dem::Solver& solver, MPI_Comm comm)
    : comm_(comm), root_(rank_of(comm) == 0), meshes_(mesh::mesh_bodies(solver)),
      bonds_(bond_set(solver)), snapshots_(dir, comm) {
  if (root_)
    series_ = std::make_unique<io::TimeSeriesWriter>(
        dir.timeseries_csv(), timeseries_columns(cfg, meshes_, bonds_ != nullptr));
}

void RunRecorder::sample(const RunState& state) {
  const auto e = state.energies();
  const double vmax = state.max_speed();
  const auto wf = state.wall_forces();
  for (mesh::MeshBody* m : meshes_) m->reduce(comm_);
  if (bonds_) bonds_->reduce(comm_);
  if (!root_) return;
  std::vector<double> row = {state.solver().time,
                             static_cast<double>(state.count()),
                             e.translational,
                             e.rotational,
                             vmax,
                             static_cast<double>(state.lost())};
  for (const auto& f : wf) row.insert(row.end(), {f.x, f.y, f.z});
  for (const mesh::MeshBody* m : meshes_) {
    const Vec3 &f = m->force(), &t = m->torque();
    row.insert(row.end(), {f.x, f.y, f.z, t.x, t.y, t.z});
  }
  if (bonds_) {
    const dem::BondCounts& b = bonds_->counts();
    row.insert(row.end(), {static_cast<double>(b.intact), static_cast<double>(b.broken_tension),
                           static_cast<double>(b.broken_shear)});
  }
  series_->append(row);
}

void RunRecorder::snapshot(const RunState& state) {
  const dem::Solver& solver = state.solver();
  const dem::ParticleStore owned = state.owned();
  snapshots_.write(owned, owned.size(), solver.steps, solver.time);
  for (const mesh::MeshBody* m : meshes_)
    snapshots_.write_mesh(m->name(), m->mesh().vertices(), m->mesh().triangles(), solver.steps,
                          solver.time);
  if (bonds_) write_bond_lines(state);
}

// The intact bonds as line segments (mesh_bonds.xdmf): each rank's bonds of its owned grains,
// gathered to rank 0. On the GPU backend the grains are where the device has them (and the
// BondSet holds the device's bonds, synced after every stretch of steps).
void RunRecorder::write_bond_lines(const RunState& state) {
  const dem::Solver& solver = state.solver();
  std::vector<double> mine;
  if (state.device())
    bonds_->segments(state.owned(), mine);
  else
    bonds_->segments(solver.particles, mine);
  const std::vector<double> all = parallel::gather_doubles(mine, comm_, 0);
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 2>> segments;
  for (std::size_t k = 0; k + 6 <= all.size(); k += 6) {
    const int v = static_cast<int>(vertices.size());
    vertices.push_back({all[k], all[k + 1], all[k + 2]});
    vertices.push_back({all[k + 3], all[k + 4], all[k + 5]});
    segments.push_back({v, v + 1});
  }
  snapshots_.write_lines("bonds", vertices, segments, solver.steps, solver.time);
}

void RunRecorder::close() {
  if (series_) series_->close();
}

namespace {

// Balance and communication of the decomposition: the slowest rank's time in ghost updates and
// collectives, ghost and migration volumes summed over ranks.
void summarise_decomposition(io::Summary& summary, const dem::Solver& solver, MPI_Comm comm) {
  int nranks = 1;
  MPI_Comm_size(comm, &nranks);
  summary.set("ranks", nranks);
  const dem::BalanceStats& bal = solver.balance();
  summary.set("decomposition.blocks", bal.blocks);
  summary.set("decomposition.method", nranks > 1 ? parallel::partition_method() : "none");
  summary.set("decomposition.imbalance", bal.imbalance);
  summary.set("decomposition.repartitions", bal.repartitions);
  summary.set("decomposition.last_imbalance_before", bal.last_before);
  summary.set("decomposition.last_imbalance_after", bal.last_after);
  const double comm_here = solver.comm_seconds();
  double comm_max = 0.0;
  MPI_Allreduce(&comm_here, &comm_max, 1, MPI_DOUBLE, MPI_MAX, comm);
  long here[3] = {static_cast<long>(solver.halo_words_per_step()),
                  static_cast<long>(solver.ghost_count()), solver.migrated()};
  long all[3] = {0, 0, 0};
  MPI_Allreduce(here, all, 3, MPI_LONG, MPI_SUM, comm);
  summary.set("decomposition.comm_seconds_max_rank", comm_max);
  summary.set("decomposition.halo_doubles_per_step", all[0]);
  summary.set("decomposition.ghosts", all[1]);
  summary.set("decomposition.migrated_particles", all[2]);
}

} // namespace

void summarise_run(io::Summary& summary, const config::Config& cfg, const DemSetup& setup,
                   const RunState& state, double wall_seconds, double particle_steps_per_second,
                   MPI_Comm comm) {
  const dem::Solver& solver = state.solver();
  summary.set("scenario", cfg.scenario());
  summary.set("particles", state.count());
  summary.set("lost_particles", state.lost());
  summary.set("backend", state.device() ? "cuda" : "cpu");
  summary.set("time_step_s", solver.settings().dt);
  summary.set("collision_time_s", setup.collision_time);
  summary.set("steps", solver.steps);
  summary.set("simulated_time_s", solver.time);
  summary.set("wall_time_s", wall_seconds);
  summary.set("neighbor_list_builds", state.neighbor_builds());
  summary.set("particle_steps_per_second", particle_steps_per_second);
  // GPU runs: steps the host solver finished itself (pour batches, decomposed rebuilds).
  if (state.device()) {
    summary.set("device.host_steps", state.device()->host_steps());
    for (const auto& [phase, s] : state.device()->phase_seconds())
      summary.set("device.phase_seconds." + phase, s);
    for (const auto& [phase, us] : state.device()->kernel_us_per_step())
      summary.set("device.kernel_us_per_step." + phase, us);
  }
  summarise_decomposition(summary, solver, comm);
  const auto e = state.energies();
  summary.set("final.kinetic_energy_J", e.translational);
  summary.set("final.max_speed_m_per_s", state.max_speed());
}

} // namespace pstac::scenarios
