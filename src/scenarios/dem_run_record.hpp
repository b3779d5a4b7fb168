// What a DEM run records as it goes (timeseries.csv, snapshots) and its summary entries, read
// from the GPU stepper while it holds the particles, else from the solver.
#pragma once

#include "core/config/config.hpp"
#include "dem/solver.hpp"
#include "io/run_directory.hpp"
#include "io/snapshot.hpp"
#include "io/summary_json.hpp"
#include "io/timeseries_csv.hpp"
#include "scenarios/dem_device.hpp"
#include "scenarios/dem_setup.hpp"

#include <cstdint>
#include <memory>
#include <mpi.h>
#include <vector>

namespace pstac::mesh {
class MeshBody;
}

namespace pstac::scenarios {

// The particle state of a run: the device's while a GPU steps the particles (use_device),
// the solver's otherwise. One place decides where each figure comes from.
class RunState {
public:
  explicit RunState(dem::Solver& solver) : solver_(solver) {}
  void use_device(DeviceStepper* device) { device_ = device; }
  DeviceStepper* device() const { return device_; }
  dem::Solver& solver() const { return solver_; }

  std::int64_t count() const;
  dem::Solver::Energies energies() const;
  double max_speed() const;
  long lost() const;
  long neighbor_builds() const;
  std::vector<Vec3> wall_forces() const;
  // This rank's particles (downloaded from the device when it holds them).
  dem::ParticleStore owned() const;

private:
  dem::Solver& solver_;
  DeviceStepper* device_ = nullptr;
};

// timeseries.csv (rank 0 writes it) and the particle and mesh snapshots (every rank).
class RunRecorder {
public:
  RunRecorder(const config::Config& cfg, const io::RunDirectory& dir, dem::Solver& solver,
              MPI_Comm comm);
  // One row: totals, wall forces, mesh forces and torques (the meshes' loads are reduced).
  void sample(const RunState& state);
  // Particles and every mesh at the solver's step, so ParaView shows them together.
  void snapshot(const RunState& state);
  void close();

private:
  void write_bond_lines(const RunState& state);

  MPI_Comm comm_;
  bool root_ = false;
  std::vector<mesh::MeshBody*> meshes_;
  dem::BondSet* bonds_ = nullptr; // the run's bonds, if any
  std::unique_ptr<io::TimeSeriesWriter> series_;
  io::SnapshotWriter snapshots_;
};

// The summary entries every DEM run shares: counts, time step, timing, backend, and the
// decomposition's balance and communication (collective: every rank calls it).
void summarise_run(io::Summary& summary, const config::Config& cfg, const DemSetup& setup,
                   const RunState& state, double wall_seconds, double particle_steps_per_second,
                   MPI_Comm comm);

} // namespace pstac::scenarios
