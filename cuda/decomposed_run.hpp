// DecomposedDeviceRun: one rank's share of a decomposed DEM run stepped on its GPU, with the
// decomposition (migration, ghosts, neighbour rows, load balance) kept by the host dem::Solver.
#pragma once

#include "dem/solver.hpp"
#include "device_dem.hpp"

#include <cstdint>
#include <vector>

namespace pstac::cuda {

// Between the solver's rebuilds the device does the work of every step: both half kicks,
// the drift, pair and wall forces; ghost motion goes through the solver's halo (host MPI:
// pack on the device, Halo::update, unpack). A step whose drift moved a particle more than
// skin/2 on some rank (or that is due by interval, or inserts) is finished by the solver: state and
// histories come down, the solver rebuilds, computes the forces and kicks, and the new
// rows go up. So the rebuild logic exists once, on the host, and a rebuild costs a
// round trip of the local state; the steps in between cost the kernels, one host
// synchronisation and the halo's bytes.
class DecomposedDeviceRun {
public:
  // Takes over the solver's current state (it computes its first forces if needed).
  // Collective. The solver must have no meshes; steps that insert particles (pours) are
  // finished on the host.
  explicit DecomposedDeviceRun(dem::Solver& solver);
  void step(long n); // collective
  // Brings the device state (owned x, v, ω, f, torque; pair and wall histories) into the
  // solver; the solver's ghosts are as of the last step's halo update.
  void pull();
  // This rank's force on each wall during the last step (not reduced over ranks).
  std::vector<Vec3> local_wall_forces();
  long host_rebuilds() const { return host_rebuilds_; }
  const DeviceDem& device() const { return dev_; }

private:
  void push();

  dem::Solver& solver_;
  DeviceDem dev_;
  bool last_on_host_ = true; // the last step's forces came from the solver
  bool pulled_ = true;
  long host_rebuilds_ = 0;
};

// The device settings of a solver's settings.
DeviceSettings device_settings(const dem::SolverSettings& s);

} // namespace pstac::cuda
