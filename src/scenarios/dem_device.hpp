// The [simulation] backend choice (auto, cpu, cuda) and the GPU stepper a DEM run uses.
#pragma once

#include "core/vec3.hpp"
#include "dem/particles.hpp"
#include "dem/solver.hpp"

#include <memory>
#include <mpi.h>
#include <string>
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
};

// Resolves `backend` ("auto", "cpu", "cuda") for this run. Returns a stepper holding the
// solver's current particles on the GPU (local rank modulo visible devices) when it resolves
// to cuda, nullptr for the CPU path. backend = cuda throws InputError when no GPU is visible,
// the build has no CUDA, or the run needs what the device path lacks (force-controlled mesh
// motions, more than 8 meshes, insertion after the start); auto then runs on the CPU and says
// why (rank 0, when `verbose`). Meshes with prescribed motions run on the device: the stepper
// evaluates their motions on the host, and after every step(n) each MeshBody reports the
// force and torque of the last step (local_force(), then force() after reduce()), as on the
// CPU. Runs on
// more than one rank use the CPU until the device halo exchange is wired to MPI.
std::unique_ptr<DeviceStepper> select_backend(const std::string& backend, dem::Solver& solver,
                                              MPI_Comm comm, bool verbose);

} // namespace pstac::scenarios
