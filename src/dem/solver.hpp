// DEM time stepping: insertion, neighbour lists, contact forces, velocity Verlet, MPI exchange.
#pragma once

#include "dem/contact_memory.hpp"
#include "dem/domain.hpp"
#include "dem/force_contributor.hpp"
#include "dem/insertion.hpp"
#include "dem/materials.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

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
};

// Parallel scheme (until the domain decomposition lands): every rank holds every particle
// ("replicated data"); a particle is owned by rank gid % nranks, which computes its forces
// and integrates it; owned state is all-gathered once per step. Each pair is evaluated in
// the same order on every rank, so results do not depend on the rank count.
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
  void insert_due();
  void step();
  // Takes over a particle state computed elsewhere (the GPU backend at the end of a run),
  // refreshing ownership and lists so that diagnostics and gathers see it.
  void adopt_particles(ParticleStore p);

  ParticleStore particles;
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
  long lost() const { return lost_; }
  long neighbor_builds() const { return list_.builds; }
  std::size_t pair_count() const { return list_.pair_count(); }
  bool owns(std::size_t i) const { return owner_[i] == rank_; }
  // Indices of the particles this rank owns (for output).
  const std::vector<std::int32_t>& owned_indices() const { return owned_[rank_]; }
  bool inserting() const;
  const std::vector<Inserter>& inserters() const { return inserters_; }

private:
  void rebuild();
  void sort_by_cell();
  void compute_forces();
  template <bool AllOwned, bool History> void pair_forces();
  [[noreturn]] void throw_undefined_pair(int a, int b) const;
  void wall_forces_on_owned();
  void exchange();
  void update_ownership();
  void remove_lost();

  MPI_Comm comm_;
  int rank_ = 0, nranks_ = 1;
  Domain domain_;
  MaterialTable materials_;
  std::vector<Wall> walls_;
  SolverSettings settings_;
  std::vector<Inserter> inserters_;
  std::vector<std::unique_ptr<ForceContributor>> contributors_;
  NeighborList list_;
  ContactMemory memory_;
  std::vector<ContactHistory> wall_history_; // particle-major: i * walls + w
  bool need_history_ = false;
  std::vector<int> owner_;
  std::vector<std::vector<std::int32_t>> owned_; // per rank, ascending indices
  std::vector<Vec3> wall_force_;                 // this rank's contribution
  long steps_since_build_ = 0;
  bool forces_valid_ = false;
  bool store_changed_ = true;
  long lost_ = 0;
  std::int64_t next_gid_ = 0;
  std::vector<double> send_, recv_;
  std::vector<int> counts_, displs_;
};

} // namespace pstac::dem
