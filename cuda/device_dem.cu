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
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cub/device/device_radix_sort.cuh>
#include <cub/device/device_reduce.cuh>
#include <string>

namespace pstac::cuda {

namespace {

// Steps launched before the host looks at the flags. Steps after a rebuild request are
// launched but return at once; a larger batch hides launch latency, a smaller wastes fewer
// launches per rebuild.
constexpr int kBatch = 32;

__global__ void count_valid_kernel(const std::int32_t* key, int n, int cells, int* valid) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  if (key[i] < cells && (i == n - 1 || key[i + 1] >= cells)) *valid = i + 1;
  if (i == 0 && key[0] >= cells) *valid = 0;
}

using detail::Vec3Sum;

} // namespace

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
  stats.lost += old_n - valid;
  n = valid;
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
    else
      list.touch.zero();
  }
  have_list = true;
  ++stats.builds;
  since_build = 0;
}

void DeviceDem::Impl::run(long steps) {
  if (decomposed)
    throw RunError("DeviceDem::run: a decomposed upload steps through kick_drift_step() and "
                   "forces_kick_step(), driven by the host solver");
  // The pair table lives in constant memory, one per process: load this engine's table
  // (another DeviceDem may have loaded its own since), once this stream's kernels are done.
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(stream));
  set_pair_table(pairs.data(), static_cast<int>(pairs.size()));
  if (!forces_valid) {
    rebuild();
    reset_exceeded();
    forces(0, false, steps == 0);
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
    const bool check = !settings.interval_rebuild;
    for (int b = 0; b < batch; ++b) {
      launch_kick_drift(pview(n), sp, x_build.data(), flags_dev.data(), b, check, stream);
      if (walls_move) launch_move_walls(wview(), sp, flags_dev.data(), b, stream);
      if (rebuild_due && b == batch - 1) break;
      forces(b, true, done + b + 1 == steps);
    }
    read_flags();
    const int exceeded = flags_host->exceeded_step;
    if (exceeded < batch || rebuild_due) {
      // Steps before `last` are complete; step `last` has kicked and drifted only.
      const int last = exceeded < batch ? exceeded : static_cast<int>(batch - 1);
      since_build += last + 1;
      rebuild();
      reset_exceeded();
      forces(0, true, done + last + 1 == steps);
      read_flags();
      done += last + 1;
    } else {
      done += batch;
      since_build += batch;
    }
  }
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
  m.n_walls = static_cast<int>(walls.size());
  m.walls.upload(walls);
  for (const dem::Wall& w : walls)
    m.walls_move =
        m.walls_move || w.velocity.x != 0.0 || w.velocity.y != 0.0 || w.velocity.z != 0.0;
  m.flags_dev.resize(1);
  PSTAC_CUDA_CHECK(cudaMemset(m.flags_dev.data(), 0, sizeof(DeviceFlags)));
  PSTAC_CUDA_CHECK(cudaMallocHost(&m.flags_host, sizeof(DeviceFlags)));
}

DeviceDem::~DeviceDem() {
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
  m.setup_grid();
  m.have_list = false;
  m.forces_valid = false;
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
