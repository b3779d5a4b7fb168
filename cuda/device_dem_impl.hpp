// DeviceDem::Impl: the device arrays and the helpers every DeviceDem source uses (internal to
// cuda/: included by device_dem.cu and device_dem_decomposed.cu only).
#pragma once

#include "bond_kernels.hpp"
#include "core/error.hpp"
#include "cuda_check.hpp"
#include "dem/contact_rows.hpp"
#include "device_buffer.hpp"
#include "device_dem.hpp"
#include "kernels.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace pstac::cuda {

namespace detail {

// Steps launched before the host looks at the flags. Steps after a rebuild request are
// launched but return at once; a larger batch hides launch latency, a smaller wastes fewer
// launches per rebuild.
constexpr int kBatch = 32;

struct Vec3Sum {
  __host__ __device__ Vec3 operator()(const Vec3& a, const Vec3& b) const { return a + b; }
};

struct ListBuffers {
  int stride = 0, capacity = 0;
  DeviceBuffer<std::int32_t> count, idx;
  DeviceBuffer<Vec3> hist_t, hist_r;
  DeviceBuffer<std::uint64_t> touch;
  NeighborView view() {
    NeighborView v;
    v.stride = stride;
    v.capacity = capacity;
    v.count = count.data();
    v.idx = idx.data();
    v.hist_t = hist_t.data();
    v.hist_r = hist_r.data();
    v.touch = touch.data();
    return v;
  }
};

// One mesh's device arrays (geometry, candidates, springs, per-particle loads).
struct MeshBuffers {
  mesh::MeshView shape; // counts only (n_vertices, n_triangles, n_edges)
  int material = 0;
  bool moves = false, history = false;
  DeviceBuffer<Vec3> ref_vertices, vertices, normals, built_vertices, tri_lo, tri_hi;
  DeviceBuffer<int> triangles, triangle_edges, edge_offsets, edge_triangles, vertex_offsets,
      vertex_triangles;
  DeviceBuffer<mesh::MeshEdge> edges;
  DeviceBuffer<std::int32_t> cand_count, cand_offsets, cand;
  DeviceBuffer<std::int32_t> spring_count;
  DeviceBuffer<std::uint64_t> spring_key;
  DeviceBuffer<dem::ContactHistory> spring_hist;
  DeviceBuffer<Vec3> force_out, torque_out;
  DeviceBuffer<std::int32_t> count_out;

  MeshDeviceView view() {
    MeshDeviceView v;
    v.geo = shape;
    v.geo.vertices = vertices.data();
    v.geo.triangles = triangles.data();
    v.geo.normals = normals.data();
    v.geo.triangle_edges = triangle_edges.data();
    v.geo.edges = edges.data();
    v.geo.edge_offsets = edge_offsets.data();
    v.geo.edge_triangles = edge_triangles.data();
    v.geo.vertex_offsets = vertex_offsets.data();
    v.geo.vertex_triangles = vertex_triangles.data();
    v.ref_vertices = ref_vertices.data();
    v.vertices = vertices.data();
    v.normals = normals.data();
    v.built_vertices = built_vertices.data();
    v.material = material;
    v.moves = moves;
    v.history = history;
    v.cand_offsets = cand_offsets.data();
    v.cand = cand.data();
    v.spring_count = spring_count.data();
    v.spring_key = spring_key.data();
    v.spring_hist = spring_hist.data();
    v.force_out = force_out.data();
    v.torque_out = torque_out.data();
    v.count_out = count_out.data();
    return v;
  }
};

// The bonds of a run (set_bonds), in (lo, hi) gid order, and their incidence lists.
struct BondBuffers {
  int n = 0;
  bool parallel = false;
  dem::ParallelBondParams pb;
  std::vector<std::int64_t> lo, hi; // the ends' gids (host; the order never changes)
  DeviceBuffer<dem::BondState> state;
  DeviceBuffer<std::int32_t> end_lo, end_hi, inc_start, inc_end, inc;
  DeviceBuffer<std::int32_t> keys, keys_sorted, values, new_of_old; // rebuild scratch
  DeviceBuffer<std::uint8_t> status;
  DeviceBuffer<long long> break_step;
  DeviceBuffer<Vec3> break_x, force, torque_lo, torque_hi;
  BondView view() {
    BondView v;
    v.n = n;
    v.parallel = parallel;
    v.pb = pb;
    v.state = state.data();
    v.end_lo = end_lo.data();
    v.end_hi = end_hi.data();
    v.status = status.data();
    v.break_step = break_step.data();
    v.break_x = break_x.data();
    v.force = force.data();
    v.torque_lo = torque_lo.data();
    v.torque_hi = torque_hi.data();
    v.inc_start = inc_start.data();
    v.inc_end = inc_end.data();
    v.inc = inc.data();
    return v;
  }
};

} // namespace detail

struct DeviceDem::Impl {
  StepParams sp;
  DeviceSettings settings;
  std::vector<dem::PairParams> pairs;
  int n = 0, ghosts = 0;
  double rmax = 0.0;
  cudaStream_t stream = nullptr;
  // Kernel timing (DeviceStats::kernel_s): events before and after each phase of one step.
  bool time_kernels = false;
  bool timing_step = false; // the step being launched records its phases
  int timed_marks = 0;      // events recorded for it
  cudaEvent_t step_events[5] = {nullptr, nullptr, nullptr, nullptr, nullptr};
  void mark(int i) {
    if (!timing_step) return;
    PSTAC_CUDA_CHECK(cudaEventRecord(step_events[i], stream));
    timed_marks = i + 1;
  }

  DeviceBuffer<std::int64_t> gid, gid_old;
  DeviceBuffer<Vec3> x, v, w, f, t, x_build;
  DeviceBuffer<double> radius, mass, inertia;
  DeviceBuffer<std::int32_t> material;
  DeviceBuffer<std::uint32_t> flags;

  // Scratch of the rebuild.
  DeviceBuffer<std::int32_t> keys, keys_sorted, values, order, cell_start, cell_end;
  DeviceBuffer<unsigned char> cub_temp;
  DeviceBuffer<int> n_valid;
  DeviceBuffer<Vec3> tmp_vec;
  DeviceBuffer<double> tmp_dbl;
  DeviceBuffer<std::int32_t> tmp_i32;
  DeviceBuffer<std::uint32_t> tmp_u32;

  detail::ListBuffers list, list_old;
  bool have_list = false;
  // Pair springs of an upload, for the first list build (rows in upload order).
  dem::ContactRows uploaded_rows;
  bool have_uploaded_rows = false;
  bool uploaded_forces = false; // the upload's f and t are its step's (not evaluated again)

  int n_walls = 0;
  DeviceBuffer<dem::Wall> walls;
  DeviceBuffer<Vec3> wall_hist_t, wall_hist_r, wall_force;
  DeviceBuffer<std::uint32_t> wall_touch;
  bool walls_move = false;

  detail::BondBuffers bonds;
  long long bond_steps = 0; // steps run since set_bonds()
  long long step_base = 0;  // number (since set_bonds) of the step at batch slot 0
  // After a rebuild's permutation (old_n slots before it): the ends follow their particles
  // and the incidence lists are sorted again (device_dem_bonds.cu).
  void rebuild_bonds(int old_n, int valid);

  std::vector<std::unique_ptr<detail::MeshBuffers>> meshes;
  DeviceBuffer<dem::PairParams> pairs_dev;     // the mesh kernel reads the table from here
  DeviceBuffer<MeshStepState> mesh_states;     // [slot * meshes + m], slot = step of the batch
  std::vector<MeshStepState> mesh_states_host; // staging
  MeshStateFn mesh_state_fn;
  bool loads_valid = false;

  DeviceBuffer<DeviceFlags> flags_dev;
  DeviceFlags* flags_host = nullptr; // pinned

  GridView grid;
  DeviceStats stats;
  bool forces_valid = false;
  // The last forces evaluated have not been applied by their second half kick yet (the
  // next kick_drift or settle_kick does it; see integrate.cu).
  bool kick_pending = false;
  bool decomposed = false; // rows come from the host solver (upload_decomposed)
  // Per owned row of a decomposed upload: entries k < split have a lower-gid partner, whose
  // spring the host stores seen from that partner (the opposite sign of the device's).
  std::vector<std::int32_t> host_split;
  // The halo's source slots (set_halo_sources) and the per-step staging of their motion.
  std::vector<std::int32_t> halo_idx_host;
  DeviceBuffer<std::int32_t> halo_idx;
  DeviceBuffer<Vec3> halo_packed;
  std::vector<Vec3> halo_host;
  long since_build = 0;
  long batches = 0; // batches launched by run() (every 16th is timed with PSTAC_CUDA_KERNEL_TIMING)

  ParticleView pview(int owned) {
    ParticleView p;
    p.n = owned;
    p.n_total = n + ghosts;
    p.gid = gid.data();
    p.x = x.data();
    p.v = v.data();
    p.w = w.data();
    p.f = f.data();
    p.t = t.data();
    p.radius = radius.data();
    p.mass = mass.data();
    p.inertia = inertia.data();
    p.material = material.data();
    p.flags = flags.data();
    return p;
  }
  WallView wview() {
    WallView wv;
    wv.n_walls = n_walls;
    wv.walls = walls.data();
    wv.hist_t = wall_hist_t.data();
    wv.hist_r = wall_hist_r.data();
    wv.touch = wall_touch.data();
    wv.force_out = wall_force.data();
    return wv;
  }

  MeshesView mview() {
    MeshesView mv;
    mv.n = static_cast<int>(meshes.size());
    for (int m = 0; m < mv.n; ++m) mv.m[m] = meshes[m]->view();
    return mv;
  }

  // Mesh states after k = first .. first + count - 1 steps of this run into slots 0 .. count-1.
  void put_mesh_states(long first, int count) {
    const std::size_t nm = meshes.size();
    if (nm == 0) return;
    if (!mesh_state_fn)
      throw RunError("DeviceDem: meshes were added but no mesh state function was set");
    mesh_states_host.resize(nm * count);
    for (int b = 0; b < count; ++b) mesh_state_fn(first + b, mesh_states_host.data() + b * nm);
    mesh_states.resize(std::max<std::size_t>(mesh_states.size(), nm * detail::kBatch));
    PSTAC_CUDA_CHECK(cudaMemcpyAsync(mesh_states.data(), mesh_states_host.data(),
                                     sizeof(MeshStepState) * nm * count, cudaMemcpyHostToDevice,
                                     stream));
  }

  void move_meshes(int step, bool check) {
    for (std::size_t m = 0; m < meshes.size(); ++m)
      if (meshes[m]->moves)
        launch_move_mesh(meshes[m]->view(), mesh_states.data() + step * meshes.size() + m, sp,
                         flags_dev.data(), step, check, stream);
  }

  // Candidates of every mesh for the particles in their new order (after the permutation).
  void build_mesh_candidates(); // device_dem.cu

  // Per-particle mesh arrays for n particles (springs start at zero).
  void size_mesh_particles(); // device_dem.cu

  void setup_grid() {
    const double min_cell = 2.0 * rmax + settings.skin;
    const Vec3 L = sp.domain.length();
    const double len[3] = {L.x, L.y, L.z};
    double inv[3];
    for (int a = 0; a < 3; ++a) {
      grid.n[a] = std::max(1, static_cast<int>(std::floor(len[a] / (min_cell > 0 ? min_cell : 1))));
      grid.n[a] = std::min(grid.n[a], 1024);
      inv[a] = grid.n[a] / len[a];
      grid.periodic[a] = sp.domain.periodic[a];
    }
    grid.lo = sp.domain.lo;
    grid.inv_size = {inv[0], inv[1], inv[2]};
  }

  template <class T> void permute(DeviceBuffer<T>& a, DeviceBuffer<T>& tmp, int count) {
    tmp.resize(a.size());
    launch_gather(a.data(), tmp.data(), order.data(), count, stream);
    a.swap(tmp);
  }

  void rebuild(); // cell sort, Verlet list, history remap (device_dem.cu)
  // The uploaded rows' springs into the entries of the first list (device_dem.cu).
  void restore_uploaded_springs();
  // Wall springs of `count` particles (particle-major, as the solver keeps them) onto the
  // device with their touch masks (device_dem.cu).
  void put_wall_springs(const std::vector<dem::ContactHistory>& springs, std::size_t count);

  void reset_exceeded() {
    // 0x7f in every byte is a large positive int: "no step exceeded skin/2".
    PSTAC_CUDA_CHECK(cudaMemsetAsync(&flags_dev.data()->exceeded_step, 0x7f, sizeof(int), stream));
  }

  void read_flags() {
    PSTAC_CUDA_CHECK(cudaMemcpyAsync(flags_host, flags_dev.data(), sizeof(DeviceFlags),
                                     cudaMemcpyDeviceToHost, stream));
    PSTAC_CUDA_CHECK(cudaStreamSynchronize(stream));
    if (flags_host->undefined_pair != 0) {
      const int k = flags_host->undefined_pair - 1;
      throw InputError("materials " + std::to_string(k / sp.n_materials) + " and " +
                       std::to_string(k % sp.n_materials) +
                       " touch on the GPU but no [contact] section is given for the pair");
    }
    if (flags_host->mesh_overflow != 0)
      throw RunError("a particle (gid low word " + std::to_string(flags_host->mesh_overflow - 1) +
                     ") touches one mesh at more than " + std::to_string(kMeshSlots) +
                     " points on the GPU (the device limit of contacts per particle and mesh)");
    if (flags_host->nonfinite != 0)
      throw RunError("a particle (gid low word " + std::to_string(flags_host->nonfinite_gid_lo) +
                     ") has a non-finite velocity on the GPU: the time step is too large for "
                     "the contact stiffness (lower [simulation] timestep_fraction)");
  }

  // Forces of batch step `step`; a step of the run (not the initial evaluation) leaves its
  // second half kick pending.
  void forces(int step, bool of_step, bool wall_out) {
    if (wall_out && n_walls > 0) wall_force.resize(static_cast<std::size_t>(n_walls) * n);
    launch_forces(pview(n), list.view(), wview(), sp, flags_dev.data(), step, wall_out, stream);
    mark(3);
    if (!meshes.empty()) {
      launch_mesh_forces(pview(n), mview(), mesh_states.data() + step * meshes.size(),
                         pairs_dev.data(), sp, flags_dev.data(), step, wall_out, stream);
      if (wall_out) loads_valid = true;
    }
    if (bonds.n > 0)
      launch_bond_forces(pview(n), bonds.view(), sp, flags_dev.data(), step, step_base + step,
                         stream);
    mark(4);
    kick_pending = of_step;
  }

  void kick_drift(int step, bool check) {
    launch_kick_drift(pview(n), sp, x_build.data(), flags_dev.data(), step, check, kick_pending,
                      stream);
    kick_pending = false;
  }

  // Applies a pending second half kick (the velocities are then those of the step's end).
  void settle_kick() {
    if (!kick_pending) return;
    launch_finish_kick(pview(n), sp, flags_dev.data(), stream);
    kick_pending = false;
    read_flags();
  }

  void run(long steps); // batches of steps with rebuilds (device_dem.cu)
};

} // namespace pstac::cuda
