// DeviceDem: device-resident state and the host loop that launches a batch of steps,
// rebuilding the neighbour list when a kernel reports a particle moved more than skin/2.
#include "core/error.hpp"
#include "cuda_check.hpp"
#include "device_buffer.hpp"
#include "device_dem.hpp"
#include "device_dem_impl.hpp"
#include "halo.hpp"
#include "kernels.hpp"

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>
#include <cub/device/device_scan.cuh>
#include <string>

namespace pstac::cuda {

namespace {

using detail::kBatch;
using detail::ListBuffers;
using detail::MeshBuffers;
using detail::Vec3Sum;

__global__ void count_valid_kernel(const std::int32_t* key, int n, int cells, int* valid) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  if (key[i] < cells && (i == n - 1 || key[i + 1] >= cells)) *valid = i + 1;
  if (i == 0 && key[0] >= cells) *valid = 0;
}

template <class T> void upload_span(DeviceBuffer<T>& b, const T* p, std::size_t n) {
  b.upload(std::vector<T>(p, p + n));
}

} // namespace

void DeviceDem::Impl::build_mesh_candidates() {
  for (auto& mp : meshes) {
    MeshBuffers& mb = *mp;
    mb.cand_count.resize(n + 1);
    mb.cand_offsets.resize(n + 1);
    mb.tri_lo.resize(std::max(mb.shape.n_triangles, 1));
    mb.tri_hi.resize(std::max(mb.shape.n_triangles, 1));
    PSTAC_CUDA_CHECK(
        cudaMemsetAsync(mb.cand_count.data(), 0, sizeof(std::int32_t) * (n + 1), stream));
    launch_mesh_candidates(pview(n), mb.view(), sp, mb.tri_lo.data(), mb.tri_hi.data(),
                           mb.cand_count.data(), nullptr, nullptr, stream);
    std::size_t bytes = 0;
    PSTAC_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(nullptr, bytes, mb.cand_count.data(),
                                                   mb.cand_offsets.data(), n + 1, stream));
    cub_temp.resize(std::max(bytes, cub_temp.size()));
    PSTAC_CUDA_CHECK(cub::DeviceScan::ExclusiveSum(cub_temp.data(), bytes, mb.cand_count.data(),
                                                   mb.cand_offsets.data(), n + 1, stream));
    std::int32_t total = 0;
    PSTAC_CUDA_CHECK(cudaMemcpyAsync(&total, mb.cand_offsets.data() + n, sizeof(std::int32_t),
                                     cudaMemcpyDeviceToHost, stream));
    PSTAC_CUDA_CHECK(cudaStreamSynchronize(stream));
    mb.cand.resize(std::max(total, 1));
    launch_mesh_candidates(pview(n), mb.view(), sp, mb.tri_lo.data(), mb.tri_hi.data(),
                           mb.cand_count.data(), mb.cand_offsets.data(), mb.cand.data(), stream);
    if (mb.shape.n_vertices > 0)
      PSTAC_CUDA_CHECK(cudaMemcpyAsync(mb.built_vertices.data(), mb.vertices.data(),
                                       sizeof(Vec3) * mb.shape.n_vertices, cudaMemcpyDeviceToDevice,
                                       stream));
    stats.mesh_candidates += total;
  }
}

void DeviceDem::Impl::size_mesh_particles() {
  for (auto& mp : meshes) {
    MeshBuffers& mb = *mp;
    mb.spring_count.resize(std::max(n, 1));
    mb.spring_count.zero();
    if (mb.history) {
      mb.spring_key.resize(static_cast<std::size_t>(std::max(n, 1)) * kMeshSlots);
      mb.spring_hist.resize(static_cast<std::size_t>(std::max(n, 1)) * kMeshSlots);
    }
    mb.force_out.resize(std::max(n, 1));
    mb.torque_out.resize(std::max(n, 1));
    mb.count_out.resize(std::max(n, 1));
    mb.cand_offsets.resize(n + 1);
    mb.cand_offsets.zero(); // no candidates until the first build
  }
  loads_valid = false;
}

void DeviceDem::Impl::put_wall_springs(const std::vector<dem::ContactHistory>& springs,
                                       std::size_t count) {
  const std::size_t nw = n_walls;
  std::vector<Vec3> wt(std::max<std::size_t>(count * nw, 1)),
      wr(sp.rolling_history ? wt.size() : 0);
  std::vector<std::uint32_t> touch(std::max<std::size_t>(count, 1), 0);
  for (std::size_t i = 0; i < count; ++i)
    for (std::size_t w = 0; w < nw; ++w) {
      const dem::ContactHistory& h = springs[i * nw + w];
      if (dem::at_rest(h)) continue;
      wt[i * nw + w] = h.tangential;
      if (sp.rolling_history) wr[i * nw + w] = h.rolling;
      touch[i] |= 1u << w;
    }
  wall_hist_t.upload(wt);
  if (sp.rolling_history) wall_hist_r.upload(wr);
  wall_touch.upload(touch);
  // Copies on the legacy stream, which the kernels' stream does not wait for.
  PSTAC_CUDA_CHECK(cudaDeviceSynchronize());
}

void DeviceDem::Impl::restore_uploaded_springs() {
  // On the host: this happens once per upload, and rows are short.
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(stream));
  const std::vector<std::int64_t> g = gid.to_host();
  const std::vector<std::int32_t> from = order.to_host(); // new particle i was upload row from[i]
  const std::vector<std::int32_t> cnt = list.count.to_host(), idx = list.idx.to_host();
  const std::size_t entries = static_cast<std::size_t>(std::max(list.capacity, 1)) * list.stride;
  std::vector<Vec3> ht(entries), hr(sp.rolling_history ? entries : 0);
  std::vector<std::uint64_t> touch(list.stride, 0);
  const dem::ContactRows& rows = uploaded_rows;
  for (int i = 0; i < n; ++i) {
    const auto row = static_cast<std::size_t>(from[i]);
    if (row >= rows.rows()) continue;
    for (int k = 0; k < cnt[i]; ++k) {
      const std::size_t e = static_cast<std::size_t>(k) * list.stride + i;
      const std::int64_t partner = g[idx[e]];
      for (std::int32_t q = rows.begin(row); q < rows.end(row); ++q) {
        if (rows.partner(q) != partner) continue;
        // Rows hold the lower-gid side's spring (as the solver); the device each side's own.
        const double sign = partner < g[i] ? -1.0 : 1.0;
        ht[e] = rows.history(q).tangential * sign;
        if (sp.rolling_history) hr[e] = rows.history(q).rolling * sign;
        if (k < 64) touch[i] |= std::uint64_t{1} << k;
        break;
      }
    }
  }
  list.hist_t.upload(ht);
  if (sp.rolling_history) list.hist_r.upload(hr);
  list.touch.upload(touch);
  // Those copies ran on the legacy stream, which the kernels' stream does not wait for.
  PSTAC_CUDA_CHECK(cudaDeviceSynchronize());
  uploaded_rows.clear();
  have_uploaded_rows = false;
}

void DeviceDem::Impl::rebuild() {
  const int cells = grid.cells();
  keys.resize(n);
  keys_sorted.resize(n);
  values.resize(n);
  order.resize(n);
  launch_cell_keys(pview(n), sp, grid, keys.data(), values.data(), stream);
  int end_bit = 1;
  while ((1LL << end_bit) <= cells) ++end_bit;
  std::size_t bytes = 0;
  PSTAC_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, bytes, keys.data(), keys_sorted.data(),
                                                   values.data(), order.data(), n, 0, end_bit,
                                                   stream));
  cub_temp.resize(bytes);
  PSTAC_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(cub_temp.data(), bytes, keys.data(),
                                                   keys_sorted.data(), values.data(), order.data(),
                                                   n, 0, end_bit, stream));
  n_valid.resize(1);
  PSTAC_CUDA_CHECK(cudaMemsetAsync(n_valid.data(), 0, sizeof(int), stream));
  if (n > 0)
    count_valid_kernel<<<blocks_for(n), kBlock, 0, stream>>>(keys_sorted.data(), n, cells,
                                                             n_valid.data());
  PSTAC_CUDA_CHECK(cudaGetLastError());
  int valid = 0;
  PSTAC_CUDA_CHECK(
      cudaMemcpyAsync(&valid, n_valid.data(), sizeof(int), cudaMemcpyDeviceToHost, stream));
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(stream));
  const int old_n = n;

  // Reorder every per-particle array; gid_old keeps the old order for the history merge.
  gid_old.resize(gid.size());
  launch_gather(gid.data(), gid_old.data(), order.data(), valid, stream);
  gid.swap(gid_old);
  permute(x, tmp_vec, valid);
  permute(v, tmp_vec, valid);
  permute(w, tmp_vec, valid);
  permute(f, tmp_vec, valid);
  permute(t, tmp_vec, valid);
  permute(radius, tmp_dbl, valid);
  permute(mass, tmp_dbl, valid);
  permute(inertia, tmp_dbl, valid);
  permute(material, tmp_i32, valid);
  permute(flags, tmp_u32, valid);
  if (n_walls > 0 && sp.history) {
    tmp_vec.resize(wall_hist_t.size());
    launch_gather_blocks(wall_hist_t.data(), tmp_vec.data(), order.data(), valid, n_walls, stream);
    wall_hist_t.swap(tmp_vec);
    if (sp.rolling_history) {
      tmp_vec.resize(wall_hist_r.size());
      launch_gather_blocks(wall_hist_r.data(), tmp_vec.data(), order.data(), valid, n_walls,
                           stream);
      wall_hist_r.swap(tmp_vec);
    }
    permute(wall_touch, tmp_u32, valid);
  }
  for (auto& mp : meshes) {
    MeshBuffers& mb = *mp;
    if (!mb.history) continue;
    permute(mb.spring_count, tmp_i32, valid);
    DeviceBuffer<std::uint64_t> keys_tmp(mb.spring_key.size());
    launch_gather_blocks(mb.spring_key.data(), keys_tmp.data(), order.data(), valid, kMeshSlots,
                         stream);
    mb.spring_key.swap(keys_tmp);
    DeviceBuffer<dem::ContactHistory> hist_tmp(mb.spring_hist.size());
    launch_gather_blocks(mb.spring_hist.data(), hist_tmp.data(), order.data(), valid, kMeshSlots,
                         stream);
    mb.spring_hist.swap(hist_tmp);
    PSTAC_CUDA_CHECK(cudaStreamSynchronize(stream)); // the temporaries die here
  }
  stats.lost += old_n - valid;
  n = valid;
  if (bonds.n > 0) rebuild_bonds(old_n, valid);
  x_build.resize(x.size());
  if (n > 0)
    PSTAC_CUDA_CHECK(cudaMemcpyAsync(x_build.data(), x.data(), sizeof(Vec3) * n,
                                     cudaMemcpyDeviceToDevice, stream));

  cell_start.resize(cells);
  cell_end.resize(cells);
  launch_cell_ranges(keys_sorted.data(), n, cells, cell_start.data(), cell_end.data(), stream);

  std::swap(list, list_old);
  list.count.resize(std::max(n, 1));
  launch_neighbor_count(pview(n), sp, grid, cell_start.data(), cell_end.data(), list.count.data(),
                        stream);
  int cap = 0;
  if (n > 0) {
    DeviceBuffer<int> d_max(1);
    bytes = 0;
    PSTAC_CUDA_CHECK(
        cub::DeviceReduce::Max(nullptr, bytes, list.count.data(), d_max.data(), n, stream));
    cub_temp.resize(std::max(bytes, cub_temp.size()));
    PSTAC_CUDA_CHECK(
        cub::DeviceReduce::Max(cub_temp.data(), bytes, list.count.data(), d_max.data(), n, stream));
    DeviceBuffer<long long> d_sum(1);
    std::size_t bytes2 = 0;
    PSTAC_CUDA_CHECK(
        cub::DeviceReduce::Sum(nullptr, bytes2, list.count.data(), d_sum.data(), n, stream));
    DeviceBuffer<unsigned char> temp2(bytes2);
    PSTAC_CUDA_CHECK(
        cub::DeviceReduce::Sum(temp2.data(), bytes2, list.count.data(), d_sum.data(), n, stream));
    long long sum = 0;
    PSTAC_CUDA_CHECK(
        cudaMemcpyAsync(&cap, d_max.data(), sizeof(int), cudaMemcpyDeviceToHost, stream));
    PSTAC_CUDA_CHECK(
        cudaMemcpyAsync(&sum, d_sum.data(), sizeof(long long), cudaMemcpyDeviceToHost, stream));
    PSTAC_CUDA_CHECK(cudaStreamSynchronize(stream));
    stats.neighbor_entries = sum;
  } else {
    stats.neighbor_entries = 0;
  }
  list.stride = std::max(n, 1);
  list.capacity = cap;
  stats.neighbor_capacity = cap;
  const std::size_t entries = static_cast<std::size_t>(std::max(cap, 1)) * list.stride;
  list.idx.resize(entries);
  if (sp.history) {
    list.hist_t.resize(entries);
    if (sp.rolling_history) list.hist_r.resize(entries);
    list.touch.resize(list.stride);
  }
  launch_neighbor_fill(pview(n), sp, grid, cell_start.data(), cell_end.data(), list.view(), stream);
  if (sp.history) {
    if (have_list)
      launch_history_remap(list_old.view(), gid_old.data(), list.view(), gid.data(), order.data(),
                           n, sp.rolling_history, stream);
    else if (have_uploaded_rows)
      restore_uploaded_springs();
    else {
      // No earlier list: no entry holds a spring. Entries k >= 64 are read whatever the
      // mask says, so the springs themselves start at zero too.
      PSTAC_CUDA_CHECK(
          cudaMemsetAsync(list.touch.data(), 0, sizeof(std::uint64_t) * list.stride, stream));
      PSTAC_CUDA_CHECK(cudaMemsetAsync(list.hist_t.data(), 0, sizeof(Vec3) * entries, stream));
      if (sp.rolling_history)
        PSTAC_CUDA_CHECK(cudaMemsetAsync(list.hist_r.data(), 0, sizeof(Vec3) * entries, stream));
    }
  }
  build_mesh_candidates();
  have_list = true;
  ++stats.builds;
  since_build = 0;
}

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}
} // namespace

void DeviceDem::Impl::run(long steps) {
  if (decomposed)
    throw RunError("DeviceDem::run: a decomposed upload steps through kick_drift_step() and "
                   "forces_kick_step(), driven by the host solver");
  // The pair table lives in constant memory, one per process: load this engine's table
  // (another DeviceDem may have loaded its own since), once this stream's kernels are done.
  // A device-wide wait: uploads through DeviceBuffer (cudaMemcpy on the legacy stream, which
  // our non-blocking stream does not wait for) may still be in flight from pageable memory.
  PSTAC_CUDA_CHECK(cudaDeviceSynchronize());
  set_pair_table(pairs.data(), static_cast<int>(pairs.size()));
  if (!forces_valid) {
    reset_exceeded();
    put_mesh_states(0, 1); // the meshes where they are at the start of this run
    move_meshes(0, false);
    rebuild();
    reset_exceeded();
    // Forces handed over with the state are kept; the walls' and meshes' loads of that step
    // are then the host's.
    step_base = bond_steps;
    if (!uploaded_forces) forces(0, false, steps == 0);
    uploaded_forces = false;
    read_flags();
    forces_valid = true;
  }
  long done = 0;
  while (done < steps) {
    long batch = std::min<long>(kBatch, steps - done);
    bool rebuild_due = false;
    if (settings.interval_rebuild) {
      const long left = settings.rebuild_interval - since_build;
      if (left <= batch) {
        batch = std::max(1L, left);
        rebuild_due = true;
      }
    }
    reset_exceeded();
    auto t0 = Clock::now();
    put_mesh_states(done + 1, static_cast<int>(batch));
    auto t1 = Clock::now();
    stats.mesh_state_s += seconds(t0, t1);
    // Mesh candidates follow the particles' skin/2 also with interval rebuilds (as the
    // CPU's MeshSearch does), so the displacement check stays on where meshes are.
    const bool check = !settings.interval_rebuild || !meshes.empty();
    const bool timed_batch = time_kernels && batches++ % 16 == 0;
    step_base = bond_steps + done + 1;
    for (int b = 0; b < batch; ++b) {
      // A step in the middle of the batch: by then the host launches ahead of the device, so
      // the events time the kernels, not the launches.
      timing_step = timed_batch && b == batch / 2;
      mark(0);
      kick_drift(b, check);
      mark(1);
      if (walls_move) launch_move_walls(wview(), sp, flags_dev.data(), b, stream);
      // A mesh that moved skin/2 always triggers a rebuild (also with interval rebuilds:
      // its candidates would be incomplete).
      move_meshes(b, true);
      mark(2);
      if (rebuild_due && b == batch - 1) break;
      forces(b, true, done + b + 1 == steps);
      timing_step = false;
    }
    timing_step = false;
    t0 = Clock::now();
    stats.launch_s += seconds(t1, t0);
    // Every step launched after one that exceeded skin/2 returned at once: nothing is pending
    // on the device then, and the branch below evaluates that step again.
    read_flags();
    t1 = Clock::now();
    stats.wait_s += seconds(t0, t1);
    if (timed_batch && timed_marks == 5) { // the batch is done: its events have completed
      for (int i = 0; i < 4; ++i) {
        float ms = 0.0f;
        PSTAC_CUDA_CHECK(cudaEventElapsedTime(&ms, step_events[i], step_events[i + 1]));
        stats.kernel_s[i] += 1e-3 * ms;
      }
      ++stats.timed_steps;
    }
    timed_marks = 0;
    const int exceeded = flags_host->exceeded_step;
    if (exceeded < batch || rebuild_due) {
      // Steps before `last` are complete; step `last` has kicked and drifted only.
      const int last = exceeded < batch ? exceeded : static_cast<int>(batch - 1);
      since_build += last + 1;
      rebuild();
      reset_exceeded();
      put_mesh_states(done + last + 1, 1); // slot 0: the state of the step evaluated again
      step_base = bond_steps + done + last + 1;
      forces(0, true, done + last + 1 == steps);
      read_flags();
      stats.rebuild_s += seconds(t1, Clock::now());
      done += last + 1;
    } else {
      done += batch;
      since_build += batch;
    }
  }
  bond_steps += steps;
  settle_kick();
}

DeviceDem::DeviceDem(const dem::Domain& domain, const std::vector<dem::PairParams>& pairs,
                     int n_materials, const std::vector<dem::Wall>& walls,
                     const DeviceSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.settings = settings;
  m.pairs = pairs;
  m.sp.domain = domain;
  m.sp.gravity = settings.gravity;
  m.sp.dt = settings.dt;
  m.sp.skin = settings.skin;
  m.sp.n_materials = n_materials;
  m.sp.rotation = settings.rotation;
  for (const dem::PairParams& p : pairs) {
    m.sp.history = m.sp.history || p.tangential == dem::TangentialLaw::History ||
                   p.rolling == dem::RollingLaw::ElasticPlastic;
    m.sp.rolling_history = m.sp.rolling_history || p.rolling == dem::RollingLaw::ElasticPlastic;
  }
  bool lin_slider = true, lin_history = true;
  for (const dem::PairParams& p : pairs) {
    if (!p.defined) continue; // never evaluated (an error flag is raised if touched)
    const bool plain = p.normal == dem::NormalLaw::Linear && p.cohesion == dem::CohesionLaw::None &&
                       (p.rolling == dem::RollingLaw::None || p.rolling_friction <= 0.0);
    lin_slider = lin_slider && plain && p.tangential == dem::TangentialLaw::Slider;
    lin_history = lin_history && plain && p.tangential == dem::TangentialLaw::History;
  }
  m.sp.laws = lin_slider ? 1 : (lin_history ? 2 : 0);
  if (std::getenv("PSTAC_CUDA_GENERIC_LAWS")) m.sp.laws = 0; // benchmark the generic kernel
  if (walls.size() > 32)
    throw InputError("the CUDA backend supports at most 32 walls; this run has " +
                     std::to_string(walls.size()));
  PSTAC_CUDA_CHECK(cudaStreamCreateWithFlags(&m.stream, cudaStreamNonBlocking));
  set_pair_table(pairs.data(), static_cast<int>(pairs.size()));
  m.pairs_dev.upload(pairs);
  m.n_walls = static_cast<int>(walls.size());
  m.walls.upload(walls);
  for (const dem::Wall& w : walls)
    m.walls_move =
        m.walls_move || w.velocity.x != 0.0 || w.velocity.y != 0.0 || w.velocity.z != 0.0;
  m.flags_dev.resize(1);
  PSTAC_CUDA_CHECK(cudaMemset(m.flags_dev.data(), 0, sizeof(DeviceFlags)));
  PSTAC_CUDA_CHECK(cudaMallocHost(&m.flags_host, sizeof(DeviceFlags)));
  m.time_kernels = std::getenv("PSTAC_CUDA_KERNEL_TIMING") != nullptr;
  if (m.time_kernels)
    for (cudaEvent_t& e : m.step_events) PSTAC_CUDA_CHECK(cudaEventCreate(&e));
}

DeviceDem::~DeviceDem() {
  for (cudaEvent_t e : impl_->step_events)
    if (e) cudaEventDestroy(e);
  if (impl_->flags_host) cudaFreeHost(impl_->flags_host);
  if (impl_->stream) cudaStreamDestroy(impl_->stream);
}

void DeviceDem::upload(const dem::ParticleStore& p) {
  Impl& m = *impl_;
  m.n = static_cast<int>(p.size());
  m.ghosts = 0;
  m.gid.upload(p.gid);
  m.x.upload(p.x);
  m.v.upload(p.v);
  m.w.upload(p.w);
  m.f.upload(p.f);
  m.t.upload(p.t);
  m.radius.upload(p.radius);
  m.mass.upload(p.mass);
  m.inertia.upload(p.inertia);
  m.material.upload(p.material);
  m.flags.upload(p.flags);
  m.rmax = 0.0;
  for (double r : p.radius) m.rmax = std::max(m.rmax, r);
  bool w_nonzero = false;
  for (const Vec3& w : p.w) w_nonzero = w_nonzero || w.x != 0.0 || w.y != 0.0 || w.z != 0.0;
  m.sp.read_w = m.settings.rotation || w_nonzero;
  for (int mat : p.material)
    if (mat < 0 || mat >= m.sp.n_materials)
      throw InputError("particle material index " + std::to_string(mat) + " out of range");
  const std::size_t nw = static_cast<std::size_t>(m.n_walls) * m.n;
  if (m.sp.history && m.n_walls > 0) {
    m.wall_hist_t.resize(nw);
    if (m.sp.rolling_history) m.wall_hist_r.resize(nw);
    m.wall_touch.resize(m.n);
    m.wall_touch.zero();
  }
  m.size_mesh_particles();
  m.setup_grid();
  m.have_list = false;
  m.forces_valid = false;
  m.kick_pending = false;
  m.uploaded_rows.clear();
  m.have_uploaded_rows = false;
  m.uploaded_forces = false;
  m.bonds = {}; // by gid into a new state: set_bonds() again
}

void DeviceDem::upload(const dem::ParticleStore& p, const dem::ContactRows& rows,
                       const std::vector<dem::ContactHistory>& walls, bool forces_current) {
  upload(p);
  Impl& m = *impl_;
  m.uploaded_forces = forces_current;
  if (!m.sp.history) return; // no law reads springs
  if (rows.rows() != p.size())
    throw RunError("DeviceDem::upload: " + std::to_string(rows.rows()) + " spring rows for " +
                   std::to_string(p.size()) + " particles");
  m.uploaded_rows = rows;
  m.have_uploaded_rows = true;
  const std::size_t nw = m.n_walls;
  if (nw == 0) return;
  if (walls.size() != p.size() * nw)
    throw RunError("DeviceDem::upload: wall springs for " + std::to_string(walls.size()) +
                   " contacts, expected " + std::to_string(p.size() * nw));
  m.put_wall_springs(walls, p.size()); // in upload order: the first rebuild permutes them
}

void DeviceDem::set_walls(const std::vector<dem::Wall>& walls) {
  Impl& m = *impl_;
  if (walls.size() != static_cast<std::size_t>(m.n_walls))
    throw RunError("DeviceDem::set_walls: the wall count changed");
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  m.walls.upload(walls);
}

void DeviceDem::add_mesh(const mesh::MeshView& reference, const mesh::MeshView& current,
                         int material, bool moves) {
  Impl& m = *impl_;
  if (m.meshes.size() >= static_cast<std::size_t>(kMaxMeshes))
    throw InputError("the CUDA backend supports at most " + std::to_string(kMaxMeshes) + " meshes");
  if (reference.n_vertices != current.n_vertices || reference.n_triangles != current.n_triangles)
    throw RunError("DeviceDem::add_mesh: reference and current meshes differ in size");
  if (material < 0 || material >= m.sp.n_materials)
    throw InputError("mesh material index " + std::to_string(material) + " out of range");
  auto mb = std::make_unique<MeshBuffers>();
  mb->shape.n_vertices = current.n_vertices;
  mb->shape.n_triangles = current.n_triangles;
  mb->shape.n_edges = current.n_edges;
  mb->material = material;
  mb->moves = moves;
  // As MeshBody: springs only when a pair with this mesh's material reads them.
  for (int k = 0; k < m.sp.n_materials; ++k) {
    const dem::PairParams& pp = m.pairs[k * m.sp.n_materials + material];
    mb->history = mb->history || pp.tangential == dem::TangentialLaw::History ||
                  pp.rolling == dem::RollingLaw::ElasticPlastic;
  }
  const std::size_t nv = current.n_vertices, nt = current.n_triangles, ne = current.n_edges;
  upload_span(mb->ref_vertices, reference.vertices, nv);
  upload_span(mb->vertices, current.vertices, nv);
  upload_span(mb->built_vertices, current.vertices, nv);
  upload_span(mb->normals, current.normals, nt);
  upload_span(mb->triangles, current.triangles, 3 * nt);
  upload_span(mb->triangle_edges, current.triangle_edges, 3 * nt);
  upload_span(mb->edges, current.edges, ne);
  upload_span(mb->edge_offsets, current.edge_offsets, ne + 1);
  upload_span(mb->edge_triangles, current.edge_triangles,
              static_cast<std::size_t>(current.edge_offsets[ne]));
  upload_span(mb->vertex_offsets, current.vertex_offsets, nv + 1);
  upload_span(mb->vertex_triangles, current.vertex_triangles,
              static_cast<std::size_t>(current.vertex_offsets[nv]));
  m.meshes.push_back(std::move(mb));
  m.size_mesh_particles();
  m.forces_valid = false;
}

int DeviceDem::mesh_count() const {
  return static_cast<int>(impl_->meshes.size());
}

void DeviceDem::set_mesh_states(MeshStateFn fn) {
  impl_->mesh_state_fn = std::move(fn);
}

std::vector<MeshLoad> DeviceDem::mesh_loads() const {
  Impl& m = *impl_;
  std::vector<MeshLoad> out(m.meshes.size());
  if (m.meshes.empty() || m.n == 0 || !m.loads_valid) return out;
  DeviceBuffer<Vec3> sum(2);
  DeviceBuffer<long long> count(1);
  std::size_t bytes = 0, bytes2 = 0;
  MeshBuffers& m0 = *m.meshes[0];
  PSTAC_CUDA_CHECK(cub::DeviceReduce::Reduce(nullptr, bytes, m0.force_out.data(), sum.data(), m.n,
                                             Vec3Sum{}, Vec3{}, m.stream));
  PSTAC_CUDA_CHECK(
      cub::DeviceReduce::Sum(nullptr, bytes2, m0.count_out.data(), count.data(), m.n, m.stream));
  DeviceBuffer<unsigned char> temp(std::max(bytes, bytes2));
  for (std::size_t k = 0; k < m.meshes.size(); ++k) {
    MeshBuffers& mb = *m.meshes[k];
    std::size_t b = temp.size();
    PSTAC_CUDA_CHECK(cub::DeviceReduce::Reduce(temp.data(), b, mb.force_out.data(), sum.data(), m.n,
                                               Vec3Sum{}, Vec3{}, m.stream));
    b = temp.size();
    PSTAC_CUDA_CHECK(cub::DeviceReduce::Reduce(temp.data(), b, mb.torque_out.data(), sum.data() + 1,
                                               m.n, Vec3Sum{}, Vec3{}, m.stream));
    b = temp.size();
    PSTAC_CUDA_CHECK(
        cub::DeviceReduce::Sum(temp.data(), b, mb.count_out.data(), count.data(), m.n, m.stream));
    PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
    const std::vector<Vec3> s = sum.to_host();
    out[k].force = s[0];
    out[k].torque = s[1];
    out[k].contacts = count.to_host()[0];
  }
  return out;
}

void DeviceDem::run(long steps) {
  impl_->run(steps);
}

namespace {

// Copies slots [first, first + count) of every particle array into p (resized to count).
template <class Impl> void copy_slots(const Impl& m, int first, int count, dem::ParticleStore& p) {
  auto get = [&](const auto& buf, auto& vec) {
    using T = typename std::remove_reference_t<decltype(vec)>::value_type;
    vec.resize(count);
    if (count > 0)
      PSTAC_CUDA_CHECK(
          cudaMemcpy(vec.data(), buf.data() + first, sizeof(T) * count, cudaMemcpyDeviceToHost));
  };
  get(m.gid, p.gid);
  get(m.x, p.x);
  get(m.v, p.v);
  get(m.w, p.w);
  get(m.f, p.f);
  get(m.t, p.t);
  get(m.radius, p.radius);
  get(m.mass, p.mass);
  get(m.inertia, p.inertia);
  get(m.material, p.material);
  get(m.flags, p.flags);
}

} // namespace

void DeviceDem::download(dem::ParticleStore& p) const {
  Impl& m = *impl_;
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  // Buffers may be longer than n after particles were lost: copy the first n.
  copy_slots(m, 0, m.n, p);
}

void DeviceDem::download_histories(dem::ContactRows& rows,
                                   std::vector<dem::ContactHistory>& walls) const {
  Impl& m = *impl_;
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  rows.clear();
  walls.clear();
  if (!m.sp.history || !m.have_list) {
    for (int i = 0; i < m.n; ++i) rows.end_row();
    walls.assign(static_cast<std::size_t>(m.n) * m.n_walls, dem::ContactHistory{});
    return;
  }
  const std::vector<std::int64_t> gid = m.gid.to_host();
  const std::vector<std::int32_t> count = m.list.count.to_host(), idx = m.list.idx.to_host();
  const std::vector<std::uint64_t> touch = m.list.touch.to_host();
  const std::vector<Vec3> ht = m.list.hist_t.to_host();
  const std::vector<Vec3> hr = m.sp.rolling_history ? m.list.hist_r.to_host() : std::vector<Vec3>{};
  for (int i = 0; i < m.n; ++i) {
    for (int k = 0; k < count[i]; ++k) {
      if (k < 64 && !((touch[i] >> k) & 1u)) continue;
      const std::size_t e = static_cast<std::size_t>(k) * m.list.stride + i;
      const std::int64_t partner = gid[idx[e]];
      // The device holds each side's own spring; the solver both entries' lower-gid one.
      const double sign = partner < gid[i] ? -1.0 : 1.0;
      const dem::ContactHistory h{ht[e] * sign, m.sp.rolling_history ? hr[e] * sign : Vec3{}};
      if (!dem::at_rest(h)) rows.add(partner, h); // rows ascend by gid, as the list does
    }
    rows.end_row();
  }
  const std::size_t nw = m.n_walls;
  walls.assign(static_cast<std::size_t>(m.n) * nw, dem::ContactHistory{});
  if (nw == 0) return;
  const std::vector<Vec3> wt = m.wall_hist_t.to_host();
  const std::vector<Vec3> wr = m.sp.rolling_history ? m.wall_hist_r.to_host() : std::vector<Vec3>{};
  const std::vector<std::uint32_t> wtouch = m.wall_touch.to_host();
  for (std::size_t i = 0; i < static_cast<std::size_t>(m.n); ++i)
    for (std::size_t w = 0; w < nw; ++w)
      if ((wtouch[i] >> w) & 1u)
        walls[i * nw + w] = {wt[i * nw + w], m.sp.rolling_history ? wr[i * nw + w] : Vec3{}};
}

std::vector<Vec3> DeviceDem::wall_forces() const {
  Impl& m = *impl_;
  std::vector<Vec3> out(m.n_walls);
  if (m.n_walls == 0 || m.n == 0 || m.wall_force.size() < static_cast<std::size_t>(m.n_walls) * m.n)
    return out;
  DeviceBuffer<Vec3> sum(m.n_walls);
  std::size_t bytes = 0;
  PSTAC_CUDA_CHECK(cub::DeviceReduce::Reduce(nullptr, bytes, m.wall_force.data(), sum.data(), m.n,
                                             Vec3Sum{}, Vec3{}, m.stream));
  DeviceBuffer<unsigned char> temp(bytes);
  for (int w = 0; w < m.n_walls; ++w)
    PSTAC_CUDA_CHECK(cub::DeviceReduce::Reduce(temp.data(), bytes,
                                               m.wall_force.data() + static_cast<long>(w) * m.n,
                                               sum.data() + w, m.n, Vec3Sum{}, Vec3{}, m.stream));
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  sum.download(out);
  return out;
}

std::vector<dem::Wall> DeviceDem::walls() const {
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(impl_->stream));
  return impl_->walls.to_host();
}

std::size_t DeviceDem::size() const {
  return static_cast<std::size_t>(impl_->n);
}

long DeviceDem::contact_entries() const {
  Impl& m = *impl_;
  DeviceBuffer<unsigned long long> c(1);
  launch_count_contacts(m.pview(m.n), m.list.view(), m.sp, c.data(), m.stream);
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  return static_cast<long>(c.to_host()[0]);
}

DeviceStats DeviceDem::stats() const {
  return impl_->stats;
}

void DeviceDem::neighbor_rows(std::vector<std::int64_t>& row_gid,
                              std::vector<std::int32_t>& offsets,
                              std::vector<std::int64_t>& neighbor_gid) const {
  Impl& m = *impl_;
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  std::vector<std::int64_t> gid = m.gid.to_host();
  gid.resize(m.n);
  std::vector<std::int32_t> count = m.list.count.to_host();
  std::vector<std::int32_t> idx = m.list.idx.to_host();
  row_gid = gid;
  offsets.assign(m.n + 1, 0);
  neighbor_gid.clear();
  for (int i = 0; i < m.n; ++i) {
    for (int k = 0; k < count[i]; ++k)
      neighbor_gid.push_back(gid[idx[static_cast<std::size_t>(k) * m.list.stride + i]]);
    offsets[i + 1] = static_cast<std::int32_t>(neighbor_gid.size());
  }
}

void DeviceDem::pack_halo(const std::int32_t* idx, int count, double* buf) const {
  launch_pack_halo(impl_->pview(impl_->n), idx, count, buf, impl_->stream);
}

void DeviceDem::unpack_halo(const double* buf, const std::int32_t* slots, int count) {
  Impl& m = *impl_;
  // Ghost slots follow the owned ones; the arrays grow to hold them, keeping owned state.
  std::vector<std::int32_t> s(count);
  if (count > 0)
    PSTAC_CUDA_CHECK(
        cudaMemcpy(s.data(), slots, sizeof(std::int32_t) * count, cudaMemcpyDeviceToHost));
  int end = m.n + m.ghosts;
  for (int k : s) {
    if (k < m.n) throw RunError("unpack_halo: slot " + std::to_string(k) + " is an owned slot");
    end = std::max(end, k + 1);
  }
  auto grow = [&](auto& buf_) {
    using T = std::remove_reference_t<decltype(*buf_.data())>;
    if (buf_.size() >= static_cast<std::size_t>(end)) return;
    DeviceBuffer<T> bigger(end);
    if (buf_.size() > 0)
      PSTAC_CUDA_CHECK(cudaMemcpyAsync(bigger.data(), buf_.data(), sizeof(T) * buf_.size(),
                                       cudaMemcpyDeviceToDevice, m.stream));
    buf_.swap(bigger);
    PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  };
  grow(m.gid), grow(m.x), grow(m.v), grow(m.w), grow(m.f), grow(m.t);
  grow(m.radius), grow(m.mass), grow(m.inertia), grow(m.material), grow(m.flags);
  m.ghosts = end - m.n;
  launch_unpack_halo(m.pview(m.n), buf, slots, count, m.stream);
}

int DeviceDem::ghost_count() const {
  return impl_->ghosts;
}

std::vector<double> DeviceDem::pack_halo_host(const std::vector<std::int32_t>& idx) const {
  DeviceBuffer<std::int32_t> d_idx;
  d_idx.upload(idx);
  PSTAC_CUDA_CHECK(cudaDeviceSynchronize()); // the upload ran on the legacy stream
  DeviceBuffer<double> d_buf(idx.size() * kHaloWords);
  pack_halo(d_idx.data(), static_cast<int>(idx.size()), d_buf.data());
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(impl_->stream));
  return d_buf.to_host();
}

void DeviceDem::unpack_halo_host(const std::vector<double>& buf,
                                 const std::vector<std::int32_t>& slots) {
  DeviceBuffer<std::int32_t> d_slots;
  d_slots.upload(slots);
  DeviceBuffer<double> d_buf;
  d_buf.upload(buf);
  unpack_halo(d_buf.data(), d_slots.data(), static_cast<int>(slots.size()));
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(impl_->stream));
}

void DeviceDem::download_ghosts(dem::ParticleStore& p) const {
  Impl& m = *impl_;
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  copy_slots(m, m.n, m.ghosts, p);
}

} // namespace pstac::cuda
