// DeviceDem: particle state resident on one GPU, stepped there with no host work per step.
#pragma once

#include "dem/contact/contact_types.hpp"
#include "dem/contact/parallel_bond_law.hpp"
#include "dem/contact_rows.hpp"
#include "dem/domain.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"
#include "device_views.hpp" // MeshStepState, MeshLoad, mesh limits
#include "mesh/mesh_filter.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace pstac::cuda {

struct DeviceSettings {
  double dt = 1e-5;
  Vec3 gravity{0.0, 0.0, -9.81};
  bool rotation = true;
  double skin = 0.0;             // Verlet skin (m)
  bool interval_rebuild = false; // rebuild every `rebuild_interval` steps instead of on skin/2
  long rebuild_interval = 100;
};

// What one run of steps did, for benchmarks and diagnostics.
struct DeviceStats {
  long builds = 0;           // neighbour-list builds so far
  long lost = 0;             // particles removed for leaving the domain
  long neighbor_entries = 0; // entries of the full list at the last build (2 per pair)
  int neighbor_capacity = 0; // longest row at the last build (ELL width)
  long mesh_candidates = 0;  // candidate triangles summed over builds and meshes
  // Host wall time of run()'s phases (s): the meshes' poses for each batch (host work the
  // device waits for), launching a batch's kernels, waiting for the batch to finish, rebuilds.
  double mesh_state_s = 0.0, launch_s = 0.0, wait_s = 0.0, rebuild_s = 0.0;
  // With PSTAC_CUDA_KERNEL_TIMING set: the device time (CUDA events) of the middle step of
  // every 16th batch, per phase: kick-drift, mesh motion (walls and meshes moved, normals),
  // pair and wall forces, mesh forces; summed over `timed_steps` steps.
  long timed_steps = 0;
  double kernel_s[4] = {0.0, 0.0, 0.0, 0.0};
};

// The same velocity-Verlet step as dem::Solver, for one rank that owns every particle:
// half kick + drift, rebuild (cell sort, full Verlet list, history remap) when a particle
// moved more than skin/2, pair and wall forces, half kick (applied by the next step's kick
// kernel, or at the end of run(): the force kernel must not change velocities its neighbours
// read). Periodic axes by minimum image.
// Physics comes from the PSTAC_HD functions the CPU solver calls.
class DeviceDem {
public:
  // `pairs` is the material pair table (n_materials² entries, MaterialTable::pairs).
  DeviceDem(const dem::Domain& domain, const std::vector<dem::PairParams>& pairs, int n_materials,
            const std::vector<dem::Wall>& walls, const DeviceSettings& settings);
  ~DeviceDem();
  DeviceDem(const DeviceDem&) = delete;
  DeviceDem& operator=(const DeviceDem&) = delete;

  // Adds a rigid triangle mesh (before upload()). `reference` is the mesh at the pose of
  // MeshStepState::pose = identity (t = 0), `current` the same mesh at its pose now (same
  // topology); both are host views, copied. `moves`: false for a body that never leaves
  // `current` (no per-step transform). Contacts: mesh_filter.hpp's filter on each particle's
  // candidate triangles, then sphere_wall_contact() + contact_force() with the pair
  // (particle material, `material`), as MeshBody::add_forces().
  void add_mesh(const mesh::MeshView& reference, const mesh::MeshView& current, int material,
                bool moves);
  int mesh_count() const;
  // Called by run() for the state of every mesh after k steps of that run (k = 0: at its
  // start), out[m] for mesh m; k increases within a batch but may step back after a rebuild.
  using MeshStateFn = std::function<void(long k, MeshStepState* out)>;
  void set_mesh_states(MeshStateFn fn);
  // The load on each mesh during the last step of the last run() (deterministic reduction).
  std::vector<MeshLoad> mesh_loads() const;

  // Bonded particles (dem::BondSet's bonds; one rank, not a decomposed upload). A bond as
  // formed: its ends' gids (lo < hi) and its state.
  struct Bond {
    std::int64_t lo = 0, hi = 0;
    dem::BondState state;
  };
  // A bond broken on the device: by tension (else shear), at the bond point `x`, in the force
  // evaluation of step `step` counted from set_bonds() (0: an evaluation before the first
  // step, when run() has no forces handed over).
  struct BondBreak {
    std::int64_t lo = 0, hi = 0;
    long long step = 0;
    bool tension = false;
    Vec3 x;
  };
  // Replaces the bonds by `bonds` (sorted by (lo, hi), no repeats; both ends must be on the
  // device): each force evaluation adds bond_force() (or parallel_bond_force() with
  // `parallel`) of every intact bond to its two grains, a particle's bonds in (lo, hi) order,
  // after its pair and mesh forces, as dem::BondSet::add_forces(). A bond that reaches its
  // strength breaks for good; one whose grain leaves the domain goes with it (not a break).
  // upload() drops the bonds: set them again after it. Throws RunError for an end not here.
  void set_bonds(const std::vector<Bond>& bonds, const dem::ParallelBondParams* parallel);
  // The intact bonds in (lo, hi) order with their state now, and every bond broken since
  // set_bonds() (in (lo, hi) order).
  void download_bonds(std::vector<Bond>& intact, std::vector<BondBreak>& broken) const;

  // Replaces the device state by `p` (forces are recomputed; contact histories start at zero).
  void upload(const dem::ParticleStore& p);
  // The same with the particles' springs as download_histories() gives them (row i and
  // walls i*nw.. belong to p's particle i; dem::Solver::owned_histories). Pair springs go
  // into the first list build; mesh springs start at zero. With `forces_current`, p.f and
  // p.t are this step's forces and the springs have been advanced by them: the device does
  // not evaluate them again (that would advance the springs twice).
  void upload(const dem::ParticleStore& p, const dem::ContactRows& rows,
              const std::vector<dem::ContactHistory>& walls, bool forces_current);
  // Replaces the walls (same count; e.g. where the host moved them).
  void set_walls(const std::vector<dem::Wall>& walls);
  // Advances `steps` steps on the device. Throws RunError on a non-finite velocity and
  // InputError when two materials without a [contact] pair touch, as the CPU solver does.
  void run(long steps);
  // The state in device order (cell-sorted; particles are identified by gid).
  void download(dem::ParticleStore& p) const;
  // The contact histories in the order of download(): per particle its pair springs keyed
  // by partner gid, seen from the lower-gid particle as dem::Solver stores them, and its
  // wall springs (particle-major; empty without history laws). Mesh springs stay here.
  void download_histories(dem::ContactRows& rows, std::vector<dem::ContactHistory>& walls) const;
  // Force exerted BY the particles ON each wall during the last step.
  std::vector<Vec3> wall_forces() const;
  std::vector<dem::Wall> walls() const;
  std::size_t size() const;
  DeviceStats stats() const;
  // Entries of the current list in contact (2 per touching pair), for benchmarks.
  long contact_entries() const;

  // The neighbour list as CSR rows of neighbour gids, row r belonging to particle gid
  // row_gid[r] (for tests against brute force).
  void neighbor_rows(std::vector<std::int64_t>& row_gid, std::vector<std::int32_t>& offsets,
                     std::vector<std::int64_t>& neighbor_gid) const;

  // Halo exchange buffers (for MPI ranks): kHaloWords doubles per particle.
  static constexpr int kHaloWords = 15;
  // Packs owned particles idx[0..count) (device array) into buf (device, count·kHaloWords).
  void pack_halo(const std::int32_t* idx, int count, double* buf) const;
  // Writes buf's particles into ghost slots slots[0..count) (device array; slots >= size()),
  // growing the ghost region to cover them.
  void unpack_halo(const double* buf, const std::int32_t* slots, int count);
  int ghost_count() const;
  // The same for host arrays (tests): returns the packed buffer / unpacks a host buffer.
  std::vector<double> pack_halo_host(const std::vector<std::int32_t>& idx) const;
  void unpack_halo_host(const std::vector<double>& buf, const std::vector<std::int32_t>& slots);
  // Ghost slots [size(), size() + ghost_count()) as a particle store (tests).
  void download_ghosts(dem::ParticleStore& p) const;

  // Decomposed runs (several ranks, or a periodic box whose images are ghosts): the host
  // dem::Solver keeps the decomposition, migrates and rebuilds; between its rebuilds the
  // device integrates and computes forces with the host's rows. One step is
  //   kick_drift_step() → host: clock, rebuild due? → no: ghost motion through the host's
  //   halo (download_motion, Halo::update, upload_ghost_motion), forces_step();
  //   yes: download_decomposed(), the host finishes the step, upload_decomposed().
  // Uploads the local store `p` (owned slots [0, owned), ghosts after, positions as on the
  // host: ghosts keep their owner's bits, pairs are formed by minimum image), the owned rows
  // of `list` with `pair_history` (one per entry), `wall_history` (owned-major) and the walls.
  void upload_decomposed(const dem::ParticleStore& p, std::size_t owned,
                         const dem::NeighborList& list,
                         const std::vector<dem::ContactHistory>& pair_history,
                         const std::vector<dem::ContactHistory>& wall_history,
                         const std::vector<dem::Wall>& walls);
  // The previous step's second half kick (when forces_step() left it pending), the first
  // half kick and the drift of the owned particles (and the walls' motion); returns whether
  // one of them moved more than skin/2 since the upload.
  bool kick_drift_step();
  // The owned slots the host's halo reads (Halo::sources()), after each upload_decomposed().
  void set_halo_sources(const std::vector<std::int32_t>& idx);
  // x, v and ω of those slots into the same slots of p (device buffers kept between steps).
  void download_motion(dem::ParticleStore& p) const;
  // x, v and ω of p's ghost slots [owned, p.size()) onto the device.
  void upload_ghost_motion(const dem::ParticleStore& p);
  // Pair and wall forces; the second half kick stays pending until the next
  // kick_drift_step() or download_decomposed(). Writes the per-wall forces when asked.
  void forces_step(bool wall_out);
  // Owned x, v, ω, force and torque into p's first owned slots (after any pending kick), and
  // the histories in the layout upload_decomposed() took them (entries out of contact: zero).
  void download_decomposed(dem::ParticleStore& p, std::vector<dem::ContactHistory>& pair_history,
                           std::vector<dem::ContactHistory>& wall_history) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace pstac::cuda
