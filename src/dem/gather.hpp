// Gathers the owned particles of every rank onto one rank, ordered by global id (for probes
// and measurements that need the whole set, e.g. a pile's free surface).
#pragma once

#include "core/vec3.hpp"
#include "dem/particles.hpp"

#include <cstdint>
#include <mpi.h>
#include <vector>

namespace pstac::dem {

class Solver;

struct GatheredParticles {
  std::vector<std::int64_t> gid;
  std::vector<Vec3> x, v;
  std::vector<double> radius, mass;
  std::vector<std::int32_t> material;
  std::vector<std::uint32_t> flags;
  std::size_t size() const { return gid.size(); }
};

// Collective over solver.comm(). Only `root` receives the particles (others get an empty set);
// root = -1 gives every rank the whole set. The solver's store may hold ghost copies and only
// part of the particles on each rank: never loop over solver.particles for global answers.
GatheredParticles gather_owned(const Solver& solver, int root = 0);

// The same from a store that holds only this rank's owned particles (e.g. the GPU stepper's
// download, RunState::owned()), over `comm`.
GatheredParticles gather_store(const ParticleStore& owned, MPI_Comm comm, int root = 0);

// This rank's owned particles in a store of their own (no ghosts), e.g. for snapshots or to
// hand them to another backend. Not collective.
ParticleStore owned_particles(const Solver& solver);

// The same, only for particles whose sphere reaches into the box [lo, hi].
GatheredParticles gather_owned_in_box(const Solver& solver, int root, const Vec3& lo,
                                      const Vec3& hi);

} // namespace pstac::dem
