// Halo plan: which owned particles each other rank (or this rank, for periodic images) keeps
// as ghosts, built at every rebuild and replayed every step to forward the ghosts' state.
#pragma once

#include "dem/particles.hpp"

#include <cstdint>
#include <mpi.h>
#include <vector>

namespace pstac::dem {

class Halo {
public:
  void reset(int nranks, int rank);
  // Owned particle i is needed by `rank` at position x + shift (rank may be this rank).
  void add(int rank, std::int32_t i, const Vec3& shift);
  // Sends the ghosts' full state and appends them to p: own periodic images first, then the
  // ghosts from each rank in ascending rank order. A ghost keeps its owner's position bits
  // in p.x; its periodic image shift goes to image[slot] (image is resized to p.size(),
  // zero for owned particles), so that every rank can form the same x_i - x_j.
  // Collective over comm.
  void create_ghosts(MPI_Comm comm, ParticleStore& p, std::vector<Vec3>& image);
  // Forwards position, velocity and angular velocity of every ghost from its owner.
  // Point-to-point with the peers found by create_ghosts().
  void update(MPI_Comm comm, ParticleStore& p);
  // Doubles this rank sends to other ranks in one update().
  std::size_t words_sent() const;
  std::size_t ghosts() const { return ghosts_; }
  // The owned particles whose state update() reads (sent to other ranks or copied to own
  // periodic images), ascending, each once.
  std::vector<std::int32_t> sources() const;

private:
  struct Target {
    std::vector<std::int32_t> index;
    std::vector<Vec3> shift;
  };
  int rank_ = 0;
  std::vector<Target> to_; // per rank; to_[rank_] are periodic images of own particles
  std::size_t self_first_ = 0;
  std::vector<int> peers_out_, peers_in_;
  std::vector<std::size_t> in_first_; // first ghost slot of each incoming peer
  std::vector<std::vector<double>> send_, recv_;
  std::size_t ghosts_ = 0;
};

} // namespace pstac::dem
