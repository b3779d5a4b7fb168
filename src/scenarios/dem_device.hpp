// The [simulation] backend choice (auto, cpu, cuda) and the GPU stepper a DEM run uses.
#pragma once

#include "core/error.hpp"
#include "core/vec3.hpp"
#include "dem/particles.hpp"
#include "dem/solver.hpp"

#include <functional>
#include <memory>
#include <mpi.h>
#include <string>
#include <utility>
#include <vector>

namespace pstac::scenarios {

// Steps the solver's particles on a GPU: the solver holds the set-up (domain, materials,
// walls, settings) and its time and step counters, the device holds the particle state.
class DeviceStepper {
public:
  virtual ~DeviceStepper() = default;
  // Advances n steps; updates solver.time, solver.steps and the solver's wall positions.
  virtual void step(long n) = 0;
  // Particle state (downloaded when it changed since the last call).
  virtual const dem::ParticleStore& particles() = 0;
  virtual std::size_t size() const = 0;
  virtual dem::Solver::Energies energies() = 0;
  virtual double max_speed() = 0;
  virtual std::vector<Vec3> wall_forces() = 0;
  virtual long lost() const = 0;
  virtual long neighbor_builds() const = 0;
  virtual std::string device() const = 0;
  // Steps the host solver ran itself (insertion steps, host rebuilds of a decomposed run).
  virtual long host_steps() const = 0;
  // Host wall time of the stepping's phases (name, seconds) where the backend measures them.
  virtual std::vector<std::pair<std::string, double>> phase_seconds() const { return {}; }
  // Device time per step of each kernel phase (microseconds; sampled steps), when measured.
  virtual std::vector<std::pair<std::string, double>> kernel_us_per_step() const { return {}; }
  // Runs the next step on the host solver, then `after` (e.g. bonding the grains), and takes
  // the state (particles, springs, bonds) back onto the device. Single-rank backend only.
  virtual void host_step(const std::function<void()>& after) {
    (void)after;
    throw RunError("this GPU backend cannot hand a step to the host");
  }
  // Gives the run's state back to the solver (for post-processing and the checkpoint).
  // Default: the particles without contact history (Solver::adopt_particles).
  virtual void hand_back(dem::Solver& solver) { solver.adopt_particles(particles(), lost()); }
};

// Resolves `backend` ("auto", "cpu", "cuda") for this run. Returns a stepper holding the
// solver's current particles on the GPU (local rank modulo visible devices) when it resolves
// to cuda, nullptr for the CPU path. backend = cuda throws InputError when no GPU is visible,
// the build has no CUDA, or the run needs what the device path lacks (force-controlled mesh
// motions, more than 8 meshes, mesh springs across a pour's insertions); auto then runs on the
// CPU and says why (rank 0, when `verbose`). A step that inserts particles (a pour's batch)
// runs on the host solver, the state going down and back up with its springs. Meshes with
// prescribed motions run on the device: the stepper evaluates their motions on the host, and after
// every step(n) each MeshBody reports the force and torque of the last step (local_force(), then
// force() after reduce()), as on the CPU. On more than one rank each rank steps its subdomain on
// its GPU (cuda::DecomposedDeviceRun), the host solver keeping the decomposition (no meshes there
// yet); `[simulation] backend = cuda-decomposed` takes that path on one rank too.
std::unique_ptr<DeviceStepper> select_backend(const std::string& backend, dem::Solver& solver,
                                              MPI_Comm comm, bool verbose);

} // namespace pstac::scenarios
