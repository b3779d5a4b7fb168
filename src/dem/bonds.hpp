// BondSet: the bonds of a bonded-particle sample (eqs. 10.1-10.6) as contact state of the
// particles they join: formed once, their forces added every step, broken bonds gone for good,
// each bond migrating with its particles between ranks.
#pragma once

#include "dem/contact/bond_law.hpp"
#include "dem/contact/parallel_bond_law.hpp"
#include "dem/domain.hpp"
#include "dem/force_contributor.hpp"
#include "dem/materials.hpp"

#include <array>
#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace pstac::dem {

struct Bond {
  std::int64_t lo = 0, hi = 0; // the particles' global ids, lo < hi
  BondState state;
};

// Where and when a bond broke: the point between its grains (split in the ratio of the radii).
struct BondBreak {
  Vec3 x;
  double time = 0.0;
  bool tension = false; // else shear
};

struct BondCounts {
  long intact = 0;
  long broken_tension = 0;
  long broken_shear = 0;
};

// Parallel scheme: every rank keeps the bonds that touch one of its owned particles, so a bond
// across a rank boundary lives on both ranks; both evaluate it by the same formula on the same
// bits (from the lower gid's side), so their copies stay identical and break in the same step.
// A particle's bond forces are added in (lo, hi) order: the same sum on any rank count. Each
// break is counted once, by the owner of the bond's lower-gid particle.
class BondSet : public ForceContributor {
public:
  // The thesis' bonds (eqs. 10.1-10.6) with `params`; with `parallel` as well, parallel bonds
  // of Potyondy & Cundall (params gives only the damping ratio).
  BondSet(Domain domain, MaterialTable materials, BondParams params);
  BondSet(Domain domain, MaterialTable materials, BondParams params, ParallelBondParams parallel);
  bool parallel() const { return parallel_; }
  const ParallelBondParams& parallel_params() const { return pb_; }

  // Bonds every owned particle to every particle (owned or ghost) whose centre lies within
  // distance_ratio (r_i + r_j) of its own (>= 1: touching or nearer). Collective only in that
  // every rank must call it at the same step; returns the bonds formed on this rank's owned
  // particles. Bonds formed earlier are kept.
  long bond(const ParticleStore& p, double distance_ratio);

  std::string name() const override { return "bonds"; }
  void advance(double t, double) override { now_ = t; }
  void on_rebuild(const ParticleStore& p) override;
  void add_forces(ParticleStore& p, const std::vector<std::int32_t>& owned, double dt) override;
  void reduce(MPI_Comm comm) override;
  void take_particle_state(const std::unordered_set<std::int64_t>& leaving,
                           std::unordered_map<std::int64_t, std::vector<double>>& out) override;
  void put_particle_state(std::int64_t gid, std::span<const double> words) override;

  // Totals over the ranks, as of the last reduce().
  const BondCounts& counts() const { return counts_; }
  // Appends the end points (6 numbers) of each bond whose lower-gid grain is owned here: its
  // centre and the partner's nearest image, so a bond across a periodic side is drawn at its
  // lower end. For snapshots (bonds as lines in ParaView). `p` is any store holding the bonds'
  // grains (the solver's, or a device backend's download): the grains are found by gid.
  void segments(const ParticleStore& p, std::vector<double>& xyz);
  // The breaks this rank counted (at the owner of the bond's lower-gid grain), in order: the
  // fracture of a tested sample. Rank-local; gather them for output.
  const std::vector<BondBreak>& breaks() const { return breaks_; }
  // The state a device backend (one rank) evolved: `intact` replaces the bonds (in (lo, hi)
  // order), and each of `broken` (lower gid, break), broken there since the last call, is
  // counted at its lower-gid grain and recorded, as add_forces() does on the host.
  void adopt(std::vector<Bond> intact,
             const std::vector<std::pair<std::int64_t, BondBreak>>& broken);
  // The grains with at least one intact bond that this rank holds (either end).
  std::unordered_set<std::int64_t> bonded_grains() const;
  // The bonds this rank holds, in (lo, hi) order (for output and tests).
  const std::vector<Bond>& bonds() const { return bonds_; }

private:
  void index(const ParticleStore& p);
  void sort_unique();
  void resolve_ends(const ParticleStore& p);

  Domain domain_;
  MaterialTable materials_;
  BondParams params_;
  bool parallel_ = false;
  ParallelBondParams pb_;
  std::vector<Bond> bonds_;
  std::vector<Bond> incoming_; // from put_particle_state(), merged by sort_unique()
  std::vector<std::array<std::int32_t, 2>> ends_; // slots of each bond's lo and hi
  bool ends_valid_ = false;
  std::unordered_map<std::int64_t, std::int32_t> slot_; // gid -> index, the owned copy first
  std::vector<char> owned_flag_;                        // per index of the last index()
  // Bonds broken, counted at their lower-gid particle (tension, shear): they travel with it.
  std::unordered_map<std::int64_t, std::array<long, 2>> broken_of_;
  std::array<long, 2> broken_orphan_{0, 0}; // of lost particles, on a rank with none owned
  BondCounts counts_;
  std::vector<BondBreak> breaks_;
  double now_ = 0.0; // time of the step being evaluated
  std::size_t indexed_size_ = 0;
};

} // namespace pstac::dem
