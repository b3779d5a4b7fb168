// DeviceDem's bonds: set by gid, ends following the particles through every rebuild's sort,
// the incidence lists re-sorted there, and the state read back for the host's BondSet.
#include "core/error.hpp"
#include "cuda_check.hpp"
#include "device_dem.hpp"
#include "device_dem_impl.hpp"

#include <algorithm>
#include <cub/device/device_radix_sort.cuh>
#include <string>
#include <unordered_map>

namespace pstac::cuda {

void DeviceDem::Impl::rebuild_bonds(int old_n, int valid) {
  detail::BondBuffers& b = bonds;
  b.new_of_old.resize(std::max(old_n, 1));
  launch_bond_remap(b.view(), order.data(), valid, old_n, b.new_of_old.data(), stream);
  // Incidence lists: entries (slot, 2 k + side) sorted by slot; the radix sort is stable, so
  // each slot's entries stay ascending in k ((lo, hi) order). Bonds no longer intact sort last.
  const int entries = 2 * b.n;
  b.keys.resize(entries);
  b.keys_sorted.resize(entries);
  b.values.resize(entries);
  b.inc.resize(entries);
  launch_bond_incidence_keys(b.view(), n, b.keys.data(), b.values.data(), stream);
  int end_bit = 1;
  while ((1LL << end_bit) <= n) ++end_bit;
  std::size_t bytes = 0;
  PSTAC_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(nullptr, bytes, b.keys.data(),
                                                   b.keys_sorted.data(), b.values.data(),
                                                   b.inc.data(), entries, 0, end_bit, stream));
  cub_temp.resize(std::max(bytes, cub_temp.size()));
  PSTAC_CUDA_CHECK(cub::DeviceRadixSort::SortPairs(cub_temp.data(), bytes, b.keys.data(),
                                                   b.keys_sorted.data(), b.values.data(),
                                                   b.inc.data(), entries, 0, end_bit, stream));
  b.inc_start.resize(std::max(n, 1));
  b.inc_end.resize(std::max(n, 1));
  launch_cell_ranges(b.keys_sorted.data(), entries, n, b.inc_start.data(), b.inc_end.data(),
                     stream);
}

void DeviceDem::set_bonds(const std::vector<Bond>& list, const dem::ParallelBondParams* parallel) {
  Impl& m = *impl_;
  if (m.decomposed) throw RunError("DeviceDem::set_bonds: bonds run on a single-rank upload only");
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  detail::BondBuffers& b = m.bonds;
  b = {};
  b.n = static_cast<int>(list.size());
  b.parallel = parallel != nullptr;
  if (parallel) b.pb = *parallel;
  m.bond_steps = 0;
  if (b.n == 0) return;
  // The ends' slots in the device's current order.
  const std::vector<std::int64_t> g = m.gid.to_host();
  std::unordered_map<std::int64_t, std::int32_t> slot;
  slot.reserve(static_cast<std::size_t>(m.n));
  for (int i = 0; i < m.n; ++i) slot.emplace(g[i], i);
  std::vector<dem::BondState> st(list.size());
  std::vector<std::int32_t> lo(list.size()), hi(list.size());
  b.lo.resize(list.size());
  b.hi.resize(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const Bond& bd = list[k];
    if (k > 0 && !(list[k - 1].lo < bd.lo || (list[k - 1].lo == bd.lo && list[k - 1].hi < bd.hi)))
      throw RunError("DeviceDem::set_bonds: bonds not in ascending (lo, hi) order at bond " +
                     std::to_string(bd.lo) + "-" + std::to_string(bd.hi));
    const auto a = slot.find(bd.lo), c = slot.find(bd.hi);
    if (a == slot.end() || c == slot.end())
      throw RunError("DeviceDem::set_bonds: particle " +
                     std::to_string(a == slot.end() ? bd.lo : bd.hi) + " of bond " +
                     std::to_string(bd.lo) + "-" + std::to_string(bd.hi) + " is not on the device");
    lo[k] = a->second;
    hi[k] = c->second;
    st[k] = bd.state;
    b.lo[k] = bd.lo;
    b.hi[k] = bd.hi;
  }
  b.state.upload(st);
  b.end_lo.upload(lo);
  b.end_hi.upload(hi);
  b.status.resize(list.size());
  b.status.zero();
  b.break_step.resize(list.size());
  b.break_x.resize(list.size());
  b.force.resize(list.size());
  b.torque_lo.resize(list.size());
  b.torque_hi.resize(list.size());
  // The copies above ran on the legacy stream; the incidence lists follow on ours.
  PSTAC_CUDA_CHECK(cudaDeviceSynchronize());
  // The incidence lists for the current order: a rebuild with the identity permutation.
  m.order.resize(std::max(m.n, 1));
  std::vector<std::int32_t> identity(static_cast<std::size_t>(m.n));
  for (int i = 0; i < m.n; ++i) identity[i] = i;
  m.order.upload(identity);
  PSTAC_CUDA_CHECK(cudaDeviceSynchronize());
  m.rebuild_bonds(m.n, m.n);
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
}

void DeviceDem::download_bonds(std::vector<Bond>& intact, std::vector<BondBreak>& broken) const {
  const Impl& m = *impl_;
  intact.clear();
  broken.clear();
  const detail::BondBuffers& b = m.bonds;
  if (b.n == 0) return;
  PSTAC_CUDA_CHECK(cudaStreamSynchronize(m.stream));
  const std::vector<dem::BondState> st = b.state.to_host();
  const std::vector<std::uint8_t> status = b.status.to_host();
  const std::vector<long long> step = b.break_step.to_host();
  const std::vector<Vec3> x = b.break_x.to_host();
  for (int k = 0; k < b.n; ++k) {
    if (status[k] == kBondIntact)
      intact.push_back({b.lo[k], b.hi[k], st[k]});
    else if (status[k] != kBondLost)
      broken.push_back({b.lo[k], b.hi[k], step[k], status[k] == kBondTension, x[k]});
  }
}

} // namespace pstac::cuda
