// DeviceDem for decomposed runs: the host solver's local store, rows and histories are
// uploaded after each of its rebuilds; between rebuilds the device steps one step per call,
// with ghost motion forwarded through the host's halo.
#include "dem/contact_rows.hpp"
#include "device_dem_impl.hpp"

#include <climits>

namespace pstac::cuda {

namespace {

template <class T>
void to_device(DeviceBuffer<T>& d, const T* h, std::size_t first, std::size_t count,
               cudaStream_t s) {
  if (count > 0)
    PSTAC_CUDA_CHECK(
        cudaMemcpyAsync(d.data() + first, h, sizeof(T) * count, cudaMemcpyHostToDevice, s));
}

template <class T>
void to_host(T* h, const DeviceBuffer<T>& d, std::size_t first, std::size_t count, cudaStream_t s) {
  if (count > 0)
    PSTAC_CUDA_CHECK(
        cudaMemcpyAsync(h, d.data() + first, sizeof(T) * count, cudaMemcpyDeviceToHost, s));
}

template <class T> void upload_all(DeviceBuffer<T>& d, const std::vector<T>& h, cudaStream_t s) {
  d.resize(h.size());
  to_device(d, h.data(), 0, h.size(), s);
}

} // namespace

void DeviceDem::upload_decomposed(const dem::ParticleStore& p, std::size_t owned,
                                  const dem::NeighborList& list,
                                  const std::vector<dem::ContactHistory>& pair_history,
                                  const std::vector<dem::ContactHistory>& wall_history,
                                  const std::vector<dem::Wall>& walls) {
  Impl& m = *impl_;
  const cudaStream_t s = m.stream;
  PSTAC_CUDA_CHECK(cudaDeviceSynchronize()); // see Impl::run
  // The pair table is one per process (constant memory): load this engine's.
  set_pair_table(m.pairs.data(), static_cast<int>(m.pairs.size()));
  m.decomposed = true;
  m.bonds = {}; // no bonds on the decomposed path (set_bonds refuses it)
  m.n = static_cast<int>(owned);
  m.ghosts = static_cast<int>(p.size() - owned);
  upload_all(m.gid, p.gid, s);
  upload_all(m.x, p.x, s);
  upload_all(m.v, p.v, s);
  upload_all(m.w, p.w, s);
  upload_all(m.f, p.f, s);
  upload_all(m.t, p.t, s);
  upload_all(m.radius, p.radius, s);
  upload_all(m.mass, p.mass, s);
  upload_all(m.inertia, p.inertia, s);
  upload_all(m.material, p.material, s);
  upload_all(m.flags, p.flags, s);
  m.x_build.resize(std::max<std::size_t>(owned, 1));
  to_device(m.x_build, p.x.data(), 0, owned, s);
  bool w_nonzero = false;
  for (const Vec3& w : p.w) w_nonzero = w_nonzero || w.x != 0.0 || w.y != 0.0 || w.z != 0.0;
  m.sp.read_w = m.settings.rotation || w_nonzero;
  if (walls.size() != static_cast<std::size_t>(m.n_walls))
    throw RunError("upload_decomposed: the wall count changed");
  m.walls.resize(walls.size());
  to_device(m.walls, walls.data(), 0, walls.size(), s);

  // The host's CSR rows as ELL columns; a history entry is marked touching when it holds a
  // spring (at rest: read as zero, as the force kernel does for untouched entries).
  const int n = m.n, stride = std::max(n, 1);
  int cap = 0;
  for (int i = 0; i < n; ++i) cap = std::max(cap, list.offsets[i + 1] - list.offsets[i]);
  const std::size_t entries = static_cast<std::size_t>(std::max(cap, 1)) * stride;
  std::vector<std::int32_t> count(stride, 0), idx(entries, 0);
  std::vector<Vec3> ht, hr;
  std::vector<std::uint64_t> touch;
  if (m.sp.history) {
    ht.assign(entries, Vec3{});
    if (m.sp.rolling_history) hr.assign(entries, Vec3{});
    touch.assign(stride, 0);
  }
  // The host keeps both entries of a pair holding the spring seen from the lower-gid
  // particle (Solver::pair_forces); the device keeps each side's own, which is its negative
  // for an entry whose partner has the lower gid (k < split).
  m.host_split.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    const int first = list.offsets[i];
    count[i] = list.offsets[i + 1] - first;
    m.host_split[i] = list.split[i] - first;
    for (int k = 0; k < count[i]; ++k) {
      const std::size_t e = static_cast<std::size_t>(k) * stride + i;
      idx[e] = list.neighbors[first + k];
      if (!m.sp.history) continue;
      const dem::ContactHistory& h = pair_history[first + k];
      if (dem::at_rest(h)) continue;
      const double sign = k < m.host_split[i] ? -1.0 : 1.0;
      ht[e] = h.tangential * sign;
      if (m.sp.rolling_history) hr[e] = h.rolling * sign;
      if (k < 64) touch[i] |= std::uint64_t{1} << k;
    }
  }
  m.list.stride = stride;
  m.list.capacity = cap;
  upload_all(m.list.count, count, s);
  upload_all(m.list.idx, idx, s);
  if (m.sp.history) {
    upload_all(m.list.hist_t, ht, s);
    if (m.sp.rolling_history) upload_all(m.list.hist_r, hr, s);
    upload_all(m.list.touch, touch, s);
  }
  m.stats.neighbor_entries = static_cast<long>(list.entry_count());
  m.stats.neighbor_capacity = cap;

  if (m.sp.history && !walls.empty()) m.put_wall_springs(wall_history, owned);
  // The vectors above are pageable and go out of scope: finish the copies now.
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(s));
  m.have_list = true;
  m.forces_valid = true;  // the host computed this step's forces
  m.kick_pending = false; // and kicked
}

bool DeviceDem::kick_drift_step() {
  Impl& m = *impl_;
  m.reset_exceeded();
  m.kick_drift(0, !m.settings.interval_rebuild);
  if (m.walls_move) launch_move_walls(m.wview(), m.sp, m.flags_dev.data(), 0, m.stream);
  m.read_flags();
  return m.flags_host->exceeded_step == 0;
}

void DeviceDem::set_halo_sources(const std::vector<std::int32_t>& idx) {
  Impl& m = *impl_;
  m.halo_idx_host = idx;
  m.halo_idx.resize(std::max<std::size_t>(idx.size(), 1));
  m.halo_packed.resize(std::max<std::size_t>(3 * idx.size(), 1));
  m.halo_host.resize(3 * idx.size());
  to_device(m.halo_idx, idx.data(), 0, idx.size(), m.stream);
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream)); // idx may change once this returns
}

void DeviceDem::download_motion(dem::ParticleStore& p) const {
  Impl& m = *impl_;
  const std::vector<std::int32_t>& idx = m.halo_idx_host;
  const int k = static_cast<int>(idx.size());
  if (k == 0) return;
  Vec3* packed = m.halo_packed.data();
  launch_gather(m.x.data(), packed, m.halo_idx.data(), k, m.stream);
  launch_gather(m.v.data(), packed + k, m.halo_idx.data(), k, m.stream);
  launch_gather(m.w.data(), packed + 2 * k, m.halo_idx.data(), k, m.stream);
  to_host(m.halo_host.data(), m.halo_packed, 0, m.halo_host.size(), m.stream);
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  const std::vector<Vec3>& h = m.halo_host;
  for (int a = 0; a < k; ++a) {
    p.x[idx[a]] = h[a];
    p.v[idx[a]] = h[k + a];
    p.w[idx[a]] = h[2 * k + a];
  }
}

void DeviceDem::upload_ghost_motion(const dem::ParticleStore& p) {
  Impl& m = *impl_;
  const std::size_t first = m.n, count = p.size() - first;
  if (count != static_cast<std::size_t>(m.ghosts))
    throw RunError("upload_ghost_motion: the ghost count changed since the upload");
  to_device(m.x, p.x.data() + first, first, count, m.stream);
  to_device(m.v, p.v.data() + first, first, count, m.stream);
  to_device(m.w, p.w.data() + first, first, count, m.stream);
  // The host arrays may change as soon as this returns.
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
}

void DeviceDem::forces_step(bool wall_out) {
  Impl& m = *impl_;
  m.forces(0, true, wall_out);
  m.read_flags();
}

void DeviceDem::download_decomposed(dem::ParticleStore& p,
                                    std::vector<dem::ContactHistory>& pair_history,
                                    std::vector<dem::ContactHistory>& wall_history) const {
  Impl& m = *impl_;
  const cudaStream_t s = m.stream;
  m.settle_kick(); // the host expects the step's end velocities
  // DeviceBuffer::download copies on the legacy stream, which does not wait for ours.
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(s));
  const std::size_t n = m.n;
  to_host(p.x.data(), m.x, 0, n, s);
  to_host(p.v.data(), m.v, 0, n, s);
  to_host(p.w.data(), m.w, 0, n, s);
  to_host(p.f.data(), m.f, 0, n, s);
  to_host(p.t.data(), m.t, 0, n, s);
  std::vector<std::int32_t> count;
  std::vector<Vec3> ht, hr, wt, wr;
  std::vector<std::uint64_t> touch;
  std::vector<std::uint32_t> wtouch;
  const std::size_t nw = m.n_walls;
  if (m.sp.history) {
    m.list.count.download(count);
    m.list.hist_t.download(ht);
    if (m.sp.rolling_history) m.list.hist_r.download(hr);
    m.list.touch.download(touch);
    if (nw > 0) {
      m.wall_hist_t.download(wt);
      if (m.sp.rolling_history) m.wall_hist_r.download(wr);
      m.wall_touch.download(wtouch);
    }
  }
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(s));
  if (!m.sp.history) return;
  std::size_t e_host = 0;
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < count[i]; ++k, ++e_host) {
      const std::size_t e = static_cast<std::size_t>(k) * m.list.stride + i;
      const bool held = k >= 64 || ((touch[i] >> k) & 1u);
      const double sign = k < m.host_split[i] ? -1.0 : 1.0; // back to the lower-gid side
      pair_history[e_host] =
          held ? dem::ContactHistory{ht[e] * sign, m.sp.rolling_history ? hr[e] * sign : Vec3{}}
               : dem::ContactHistory{};
    }
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t w = 0; w < nw; ++w) {
      const bool held = (wtouch[i] >> w) & 1u;
      wall_history[i * nw + w] =
          held ? dem::ContactHistory{wt[i * nw + w], m.sp.rolling_history ? wr[i * nw + w] : Vec3{}}
               : dem::ContactHistory{};
    }
}

} // namespace pstac::cuda
