// DEM time stepping on a spatial domain decomposition: insertion, migration, ghost exchange,
// neighbour lists, contact forces, velocity Verlet, load balance.
#pragma once

#include "dem/contact/contact_types.hpp"
#include "dem/contact_rows.hpp"
#include "dem/domain.hpp"
#include "dem/force_contributor.hpp"
#include "dem/halo.hpp"
#include "dem/insertion.hpp"
#include "dem/materials.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"
#include "parallel/block_grid.hpp"

#include <memory>
#include <mpi.h>
#include <vector>

namespace pstac::dem {

struct SolverSettings {
  double dt = 1e-5;
  Vec3 gravity{0.0, 0.0, -9.81};
  bool rotation = true; // false: translation only (the thesis model, see DESIGN.md)
  double skin = 0.0;    // neighbour-list skin (m)
  NeighborList::Mode rebuild = NeighborList::Mode::Displacement;
  long rebuild_interval = 100;
  // Re-partition the blocks when max/mean work per rank exceeds this at a rebuild (0: never).
  double balance_threshold = 1.2;
  // At most one re-partition per this many rebuilds (a partition costs a migration).
  long balance_every = 10;
  // Blocks at least this wide (0: one neighbour cut-off); see Solver::fix_blocks.
  double min_block_width = 0.0;
};

// Load-balance bookkeeping, the same on every rank.
struct BalanceStats {
  double imbalance = 1.0;   // max/mean work per rank at the last rebuild
  double last_before = 1.0; // around the last re-partition
  double last_after = 1.0;
  long repartitions = 0;
  std::size_t blocks = 0;
};

// Parallel scheme: the domain is cut into blocks (parallel::BlockGrid), each owned by one rank
// (METIS or bisection, weighted by particles and contacts). A rank stores its owned particles
// in slots [0, owned) and ghost copies of the particles within one block of its blocks in the
// slots after them (periodic images are ghosts too, also on one rank). Each owner sums the
// forces of its full neighbour rows in global-id order, so a particle's trajectory does not
// depend on the rank count. Particles migrate, with their contact history, at rebuilds.
class Solver {
public:
  Solver(MPI_Comm comm, Domain domain, MaterialTable materials, std::vector<Wall> walls,
         SolverSettings settings);

  void add_inserter(InsertSpec spec) { inserters_.emplace_back(std::move(spec)); }
  // Bodies such as moving meshes; the solver owns them and calls them every step.
  void add_contributor(std::unique_ptr<ForceContributor> c) {
    contributors_.push_back(std::move(c));
  }
  const std::vector<std::unique_ptr<ForceContributor>>& contributors() const {
    return contributors_;
  }
  // Inserts what is due now (done by step() too); call before the first step for t = 0.
  // Collective. Particles may also be added to `particles` directly: they belong to the rank
  // that adds them until the next rebuild moves them to their block's owner.
  void insert_due();
  // A coupled run's fluid patches are the blocks: blocks at least `min_width` wide, never
  // re-partitioned, set up now (a rebuild, collective) so that their owners are known before
  // the next forces: before the run's first step (a set-up may have stepped, e.g. a sample).
  void fix_blocks(double min_width);
  void step(); // collective
  // Takes over a particle state computed elsewhere (the GPU backend at the end of a run):
  // the particles of this rank, with `lost` the count lost there. Histories start at zero.
  // Collective (a rebuild follows).
  void adopt_particles(ParticleStore p, long lost);
  // The same with the particles' contact histories (row i and walls i*nw.. belong to p's i).
  void adopt_particles(ParticleStore p, std::vector<ContactHistory> wall_history, ContactRows rows,
                       long lost);

  ParticleStore particles; // owned particles first, then ghosts
  double time = 0.0;
  long steps = 0;

  const SolverSettings& settings() const { return settings_; }
  const Domain& domain() const { return domain_; }
  const std::vector<Wall>& walls() const { return walls_; }
  std::vector<Wall>& walls() { return walls_; }
  const MaterialTable& materials() const { return materials_; }
  MPI_Comm comm() const { return comm_; }

  // Global diagnostics (collective: every rank must call them together).
  struct Energies {
    double translational = 0.0, rotational = 0.0, gravitational = 0.0;
  };
  Energies energies() const;
  double max_speed() const;
  // Force exerted BY the particles ON each wall during the last step (summed over ranks).
  std::vector<Vec3> wall_forces() const;

  // The same on every rank: particles in the whole domain, lost through open sides.
  std::int64_t particle_count() const { return global_count_; }
  long lost() const { return lost_; }
  long neighbor_builds() const { return list_.builds; }
  std::size_t owned_count() const { return owned_.size(); }
  std::size_t ghost_count() const { return n_local_built_ - owned_.size(); }
  std::size_t pair_entries() const { return list_.entry_count(); } // this rank's rows
  bool owns(std::size_t i) const { return i < owned_.size(); }
  // Indices of the particles this rank owns (0 .. owned-1), for output and probes.
  const std::vector<std::int32_t>& owned_indices() const { return owned_; }
  bool inserting() const;
  // Whether the particles' forces (and the springs they advanced) are this step's already.
  bool forces_valid() const { return forces_valid_; }
  // How many of the next `limit` steps run before the first that inserts particles (an
  // inserter due at that step's time, summed as advance_clock() does); `limit` if none.
  long steps_before_insertion(long limit) const;
  const std::vector<Inserter>& inserters() const { return inserters_; }
  const BalanceStats& balance() const { return balance_; }
  const parallel::BlockGrid& blocks() const { return blocks_; }
  const std::vector<int>& block_owner() const { return block_owner_; }
  // Seconds this rank spent in ghost updates and collective checks since the start, and
  // the doubles it sent per step to other ranks in ghost updates.
  double comm_seconds() const { return comm_seconds_; }
  // Particles this rank sent to other ranks at rebuilds since the start (migration).
  long migrated() const { return migrated_; }
  std::size_t halo_words_per_step() const { return halo_.words_sent(); }
  // Contact history of owned particle i's row (partner gids ascending), e.g. for checkpoints.
  const NeighborList& neighbor_list() const { return list_; }
  const std::vector<ContactHistory>& pair_history() const {
    sync_springs();
    return pair_history_;
  }
  const std::vector<ContactHistory>& wall_history() const { return wall_history_; }
  // The owned particles' pair springs as rows (in owned_indices() order, the order of
  // dem::owned_particles) and their wall springs (owned-major), as adopt_particles takes them.
  void owned_histories(ContactRows& rows, std::vector<ContactHistory>& walls) const;
  // Restart: replaces the particles of this rank (all owned) with their saved histories.
  void restore(ParticleStore owned, std::vector<ContactHistory> wall_history, ContactRows rows,
               double t, long step_count, std::int64_t next_gid, long lost);
  std::int64_t next_gid() const { return next_gid_; }
  std::vector<Inserter>& inserters() { return inserters_; }

  // Hooks of the GPU backend for decomposed runs (scenarios/dem_device_decomposed): the
  // device integrates and computes forces between rebuilds, the solver keeps the
  // decomposition. step() is prepare_forces(); kick_drift_owned(); advance_clock();
  // finish_step(needs a rebuild); the device replaces the first and, between rebuilds, the
  // force part of the last.
  void prepare_forces(); // collective: first rebuild and forces, if not done yet
  void kick_drift_owned() { kick_drift(false); }
  void advance_clock(); // walls, bodies, time and step counters, due insertions (collective)
  // Collective: whether a rebuild is due this step, given whether an owned particle of this
  // rank moved more than skin/2 (-1: test the solver's own positions).
  bool rebuild_due(int moved_locally);
  // Rebuild (when asked) or ghost update, forces, second half kick (collective).
  void finish_step(bool rebuild_now);
  void update_ghosts(); // owners' x, v, ω to their ghosts (collective)
  const Halo& halo() const { return halo_; }
  // Writable: whoever writes springs (the GPU path handing them back) makes the force loop
  // recompute which entries hold one.
  std::vector<ContactHistory>& pair_history() {
    sync_springs();
    springs_known_ = false;
    return pair_history_;
  }
  std::vector<ContactHistory>& wall_history() { return wall_history_; }
  const std::vector<Vec3>& images() const { return image_; }
  // This rank's force on each wall during the last step (not reduced over ranks).
  const std::vector<Vec3>& local_wall_forces() const { return wall_force_; }

private:
  // solver_rebuild.cpp
  void rebuild();
  void save_rows(std::size_t i, std::vector<std::int64_t>& partners,
                 std::vector<ContactHistory>& row) const;
  void setup_blocks(double cutoff);
  void rebalance_if_needed(const std::vector<std::int32_t>& mine, const std::vector<int>& block);
  void migrate(const std::vector<std::int32_t>& mine, const std::vector<int>& dest);
  void sort_owned();
  void make_ghosts();
  double cutoff() const;
  bool needs_rebuild();

  // solver.cpp
  void compute_forces();
  void wall_forces_on_owned();
  // solver_pair_forces.cpp
  template <bool History> void pair_forces();
  void add_low_shares();
  [[noreturn]] void throw_undefined_pair(int a, int b) const;

  MPI_Comm comm_;
  int rank_ = 0, nranks_ = 1;
  Domain domain_;
  MaterialTable materials_;
  std::vector<Wall> walls_;
  SolverSettings settings_;
  std::vector<Inserter> inserters_;
  std::vector<std::unique_ptr<ForceContributor>> contributors_;
  NeighborList list_;
  // One per list entry. A pair of two owned particles keeps its spring in both rows; during
  // the steps only the lower-gid row's copy is current, and sync_springs() brings the other
  // up to date before anyone reads the rows (mutable: readers of a const solver sync too).
  mutable std::vector<ContactHistory> pair_history_;
  mutable bool springs_synced_ = true;
  void sync_springs() const;
  // Per entry: whether its spring may be non-zero (a zero one need not be reset when the
  // pair is apart, which saves writing every apart entry's spring each step).
  std::vector<std::uint8_t> spring_set_;
  bool springs_known_ = false; // spring_set_ describes pair_history_
  struct LowShare {
    Vec3 force, torque;
  };
  std::vector<LowShare> low_share_;        // what a low-part row entry gives its particle
  std::vector<std::uint8_t> low_touching_; // whether that entry is a contact now
  std::vector<std::int32_t> low_contacts_; // contacts with lower-gid partners per row now
  struct BatchEntry {
    std::int32_t entry, row;
  };
  std::vector<BatchEntry> batch_; // the force loop's contacts in a block of rows
  std::vector<Vec3> image_;  // periodic shift of each local particle (ghost images; 0 if owned)
  ContactRows saved_rows_;   // between unpacking and the list rebuild
  ContactRows pending_rows_; // appended (restored) particles' rows
  std::vector<ContactHistory> pending_walls_; // and their wall histories
  double cutoff_cache_ = 0.0;
  bool force_partition_ = false;
  std::vector<ContactHistory> wall_history_; // owned particle-major: i * walls + w
  bool need_history_ = false;
  std::vector<std::int32_t> owned_;
  std::size_t n_local_built_ = 0; // store size (owned + ghosts) at the last rebuild
  std::vector<Vec3> x_at_build_;
  // The half kick and drift of the owned particles; with `check`, returns whether one of them
  // (slots [0, owned) as built) is now more than skin/2 from where the last build saw it: the
  // displacement test of rebuild_due() in the same pass over the positions.
  int kick_drift(bool check);
  parallel::BlockGrid blocks_;
  bool blocks_ready_ = false;
  std::vector<int> block_owner_;
  BalanceStats balance_;
  long rebuilds_since_balance_ = 0;
  Halo halo_;
  std::vector<Vec3> wall_force_; // this rank's contribution
  long steps_since_build_ = 0;
  bool forces_valid_ = false;
  bool store_changed_ = true;
  long lost_ = 0;
  std::int64_t global_count_ = 0;
  std::int64_t next_gid_ = 0;
  double comm_seconds_ = 0.0;
  long migrated_ = 0;
};

} // namespace pstac::dem
