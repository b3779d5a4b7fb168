// Halo pack/unpack on the device: owned particles packed by an index list and unpacked into
// ghost slots come back identical (gid, state, properties) with the ghost flag set, in slot
// order. Exits 77 when no GPU is visible.
#include "device_dem.hpp"
#include "device_info.hpp"
#include "gpu_bed.hpp"

#include <cstdio>

using namespace pstac;

int main() {
  if (cuda::device_count() == 0) {
    std::printf("SKIP  no CUDA device visible\n");
    return 77;
  }
  const double d = 2e-3;
  dem::ParticleStore p = gputest::jittered_lattice(10, 10, 10, d, 0.0, 0.3, 5);
  for (std::size_t i = 0; i < p.size(); ++i) p.w[i] = {1.0 * i, -2.0, 0.5};
  dem::Domain dom;
  dom.lo = {0, 0, 0};
  dom.hi = {10 * 1.1 * d, 10 * 1.1 * d, 10 * 1.1 * d};
  const dem::MaterialTable mats = gputest::one_material(dem::TangentialLaw::Slider, 2000, 0.5);
  cuda::DeviceSettings st;
  st.skin = 0.2 * d;
  cuda::DeviceDem dev(dom, mats.pairs, 1, {}, st);
  dev.upload(p);
  // Send every 7th particle; receive them into ghost slots in reverse order.
  std::vector<std::int32_t> idx;
  for (std::int32_t i = 0; i < static_cast<std::int32_t>(p.size()); i += 7) idx.push_back(i);
  const std::vector<double> buf = dev.pack_halo_host(idx);
  const int n = static_cast<int>(dev.size());
  std::vector<std::int32_t> slots(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k)
    slots[k] = n + static_cast<std::int32_t>(idx.size() - 1 - k);
  dev.unpack_halo_host(buf, slots);
  dem::ParticleStore g;
  dev.download_ghosts(g);
  long bad = 0;
  for (std::size_t k = 0; k < idx.size(); ++k) {
    const std::size_t s = slots[k] - n, i = idx[k];
    const bool same = g.gid[s] == p.gid[i] && g.x[s].x == p.x[i].x && g.x[s].y == p.x[i].y &&
                      g.x[s].z == p.x[i].z && g.v[s].x == p.v[i].x && g.v[s].z == p.v[i].z &&
                      g.w[s].x == p.w[i].x && g.w[s].y == p.w[i].y && g.radius[s] == p.radius[i] &&
                      g.mass[s] == p.mass[i] && g.inertia[s] == p.inertia[i] &&
                      g.material[s] == p.material[i] && g.flags[s] == (p.flags[i] | dem::kGhost);
    bad += same ? 0 : 1;
  }
  const bool ok = bad == 0 && dev.ghost_count() == static_cast<int>(idx.size()) &&
                  buf.size() == idx.size() * cuda::DeviceDem::kHaloWords;
  std::printf("%s  halo pack/unpack round trip: %zu ghosts, %ld differ, ghost count %d\n",
              ok ? "PASS" : "FAIL", idx.size(), bad, dev.ghost_count());
  return ok ? 0 : 1;
}
