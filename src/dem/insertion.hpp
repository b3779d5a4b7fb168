// Particle insertion: HCP lattice fill, random non-overlapping packing, pouring at a rate.
#pragma once

#include "dem/domain.hpp"
#include "dem/particles.hpp"
#include "dem/region.hpp"
#include "dem/size_distribution.hpp"

#include <cstdint>
#include <random>
#include <string>

namespace pstac::dem {

struct InsertSpec {
  enum class Mode { Lattice, Random, Pour };
  std::string name;
  Mode mode = Mode::Pour;
  Region region;
  SizeDistribution sizes = SizeDistribution::mono(1e-3);
  int material = 0;
  double density = 1000.0;
  long count = 0;          // lattice: at most this many (0 = fill); random/pour: how many
  double fraction = 0.0;   // random: stop at this solid fraction of the region (0 = by count)
  double rate = 0.0;       // pour: particles per second
  double interval = 0.01;  // pour: time between batches (s)
  double start = 0.0;      // time of the first insertion (s)
  double gap = 0.0;        // lattice: extra spacing as a fraction of the largest diameter
  Vec3 velocity;           // initial velocity
  std::uint32_t flags = 0; // e.g. kFixed for a sheet of fixed particles
  std::uint64_t seed = 1;
};

// Inserts one spec's particles over time. Every rank runs the same inserter with the same
// seed, so the particles (ids, positions, radii) are identical everywhere.
class Inserter {
public:
  explicit Inserter(InsertSpec spec);

  // Inserts what is due at time t; returns the number inserted. Positions never overlap
  // existing particles or each other. `next_gid` is advanced.
  std::size_t insert_due(double t, ParticleStore& p, std::int64_t& next_gid);
  bool finished() const { return done_; }
  // Whether insert_due(t, ...) would try to insert now (cheap; no particles are looked at).
  bool due(double t) const;
  long inserted() const { return inserted_; }
  // Particles asked for but not placed: for lattice/random, those that found no free space
  // (random sequential addition jams near a solid fraction of 0.3); for a pour, those still
  // waiting for space when it ended or at the last call.
  long shortfall() const { return shortfall_; }
  long requested() const { return requested_; }
  const InsertSpec& spec() const { return spec_; }

  // Progress for checkpoints: counters, whether done, next pour time and the random stream.
  struct State {
    long inserted = 0, shortfall = 0, requested = 0;
    bool done = false;
    double next_batch = 0.0;
    std::string rng; // std::mt19937_64 written with operator<<
  };
  State state() const;
  void set_state(const State& s);

private:
  std::size_t fill_lattice(ParticleStore& p, std::int64_t& next_gid);
  std::size_t place_random(long wanted, ParticleStore& p, std::int64_t& next_gid);

  InsertSpec spec_;
  std::mt19937_64 rng_;
  long inserted_ = 0;
  long shortfall_ = 0;
  long requested_ = 0;
  bool done_ = false;
  double next_batch_ = 0.0;
};

} // namespace pstac::dem
