// ForceContributor: a body other than particles and analytic walls (a moving triangle mesh,
// later a fluid) that adds contact forces to owned particles; the solver calls it each step.
#pragma once

#include "dem/particles.hpp"

#include <cstdint>
#include <mpi.h>
#include <span>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace pstac::dem {

class ForceContributor {
public:
  virtual ~ForceContributor() = default;
  virtual std::string name() const = 0;
  // Moves the body to time t (after the particles' drift of the step that ends at t).
  virtual void advance(double t, double dt) = 0;
  // Particles were re-sorted, inserted, removed or moved a skin: rebuild search structures.
  // Per-contact state must be keyed by global id, not by index.
  virtual void on_rebuild(const ParticleStore& p) = 0;
  // Adds forces and torques on the owned particles `owned` (indices into p; p also holds
  // ghost copies of other ranks' particles, which get no force here).
  virtual void add_forces(ParticleStore& p, const std::vector<std::int32_t>& owned, double dt) = 0;
  // Sums per-rank results (force, torque on the body) over `comm`; collective.
  virtual void reduce(MPI_Comm comm) = 0;

  // Migration: per-particle state (e.g. contact springs) of the particles in `leaving`, which
  // move to another rank, is removed here and returned as words per gid; the receiving rank
  // gets it back through put_particle_state(). Bodies without such state keep the defaults.
  virtual void take_particle_state(const std::unordered_set<std::int64_t>& leaving,
                                   std::unordered_map<std::int64_t, std::vector<double>>& out) {
    (void)leaving;
    (void)out;
  }
  virtual void put_particle_state(std::int64_t gid, std::span<const double> words) {
    (void)gid;
    (void)words;
  }
  // Restart: puts the body where it is at time t. Throws InputError when its state is not a
  // function of time (a force-controlled motion) and so cannot be restored.
  virtual void restart_at(double t, double dt) {
    (void)t;
    (void)dt;
  }
};

} // namespace pstac::dem
