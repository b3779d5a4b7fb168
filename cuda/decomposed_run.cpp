#include "decomposed_run.hpp"

#include "core/error.hpp"

namespace pstac::cuda {

DeviceSettings device_settings(const dem::SolverSettings& s) {
  DeviceSettings d;
  d.dt = s.dt;
  d.gravity = s.gravity;
  d.rotation = s.rotation;
  d.skin = s.skin;
  d.interval_rebuild = s.rebuild == dem::NeighborList::Mode::Interval;
  d.rebuild_interval = s.rebuild_interval;
  return d;
}

DecomposedDeviceRun::DecomposedDeviceRun(dem::Solver& solver)
    : solver_(solver), dev_(solver.domain(), solver.materials().pairs, solver.materials().count(),
                            solver.walls(), device_settings(solver.settings())) {
  if (!solver.contributors().empty())
    throw InputError("the decomposed GPU path does not take meshes ([mesh.*]) yet");
  solver_.prepare_forces();
  push();
}

void DecomposedDeviceRun::push() {
  dev_.upload_decomposed(solver_.particles, solver_.owned_count(), solver_.neighbor_list(),
                         solver_.pair_history(), solver_.wall_history(), solver_.walls());
  dev_.set_halo_sources(solver_.halo().sources());
  pulled_ = true;
}

void DecomposedDeviceRun::pull() {
  if (pulled_) return;
  dev_.download_decomposed(solver_.particles, solver_.pair_history(), solver_.wall_history());
  pulled_ = true;
}

void DecomposedDeviceRun::step(long n) {
  for (long k = 0; k < n; ++k) {
    // A step that inserts (a pour's batch) is finished on the host: advance_clock()
    // inserts into the host store, which must hold the drifted state first.
    const bool inserts = solver_.steps_before_insertion(1) == 0; // the same on every rank
    const bool moved = dev_.kick_drift_step();
    pulled_ = false;
    if (inserts) pull();
    solver_.advance_clock();
    const bool due = solver_.rebuild_due(moved ? 1 : 0); // collective: every rank asks
    if (inserts || due) {
      pull();
      solver_.finish_step(true);
      push();
      last_on_host_ = true;
      ++host_rebuilds_;
    } else {
      dev_.download_motion(solver_.particles);
      solver_.update_ghosts();
      dev_.upload_ghost_motion(solver_.particles);
      dev_.forces_step(k == n - 1);
      last_on_host_ = false;
    }
  }
}

std::vector<Vec3> DecomposedDeviceRun::local_wall_forces() {
  if (last_on_host_) return solver_.local_wall_forces();
  return dev_.wall_forces();
}

} // namespace pstac::cuda
