// GPU neighbour list equals brute force: every particle's row holds exactly the particles
// within (r_i + skin) + r_j (minimum image on periodic axes), ordered by gid. Several boxes:
// closed, periodic in x and y, and periodic with only 1 or 2 cells along an axis (the cell
// loop must not visit a cell twice). Exits 77 when no GPU is visible.
#include "device_dem.hpp"
#include "device_info.hpp"
#include "gpu_bed.hpp"

#include <algorithm>
#include <cstdio>
#include <map>

using namespace pstac;

namespace {

bool check_case(const char* name, const dem::Domain& domain, dem::ParticleStore p, double skin) {
  const dem::MaterialTable mats = gputest::one_material(dem::TangentialLaw::History, 2000, 0.5);
  cuda::DeviceSettings st;
  st.skin = skin;
  cuda::DeviceDem dev(domain, mats.pairs, 1, {}, st);
  dev.upload(p);
  dev.run(0); // builds the list and evaluates forces
  dem::ParticleStore q;
  dev.download(q); // wrapped and cell-sorted positions, as the list was built from
  std::vector<std::int64_t> row_gid, nb;
  std::vector<std::int32_t> off;
  dev.neighbor_rows(row_gid, off, nb);
  const std::size_t n = q.size();
  long mismatched_rows = 0, unsorted = 0, entries = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::int64_t> brute;
    const double ri = q.radius[i] + skin;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double cut = ri + q.radius[j];
      if (norm2(domain.displacement(q.x[i], q.x[j])) < cut * cut) brute.push_back(q.gid[j]);
    }
    std::sort(brute.begin(), brute.end());
    std::vector<std::int64_t> row(nb.begin() + off[i], nb.begin() + off[i + 1]);
    entries += static_cast<long>(row.size());
    if (!std::is_sorted(row.begin(), row.end())) ++unsorted;
    std::sort(row.begin(), row.end());
    if (row != brute || row_gid[i] != q.gid[i]) ++mismatched_rows;
  }
  const bool ok = mismatched_rows == 0 && unsorted == 0 && entries > 0 && n == p.size();
  std::printf("%s  neighbour list vs brute force, %s: %zu particles, %ld entries, %ld rows differ, "
              "%ld rows not in gid order\n",
              ok ? "PASS" : "FAIL", name, n, entries, mismatched_rows, unsorted);
  return ok;
}

} // namespace

int main() {
  if (cuda::device_count() == 0) {
    std::printf("SKIP  no CUDA device visible\n");
    return 77;
  }
  std::printf("device: %s\n", cuda::device_description(0).c_str());
  const double d = 2e-3;
  bool ok = true;
  {
    dem::Domain dom;
    dom.lo = {0, 0, 0};
    dom.hi = {20 * 1.1 * d, 20 * 1.1 * d, 12 * 1.1 * d};
    ok = check_case("closed box", dom, gputest::jittered_lattice(20, 20, 12, d, 0.0, 0.0, 1),
                    0.2 * d) &&
         ok;
  }
  {
    // Particles straddle the periodic sides (lattice shifted by half a spacing and wrapped).
    dem::Domain dom;
    dom.lo = {0, 0, 0};
    dom.hi = {20 * 1.1 * d, 16 * 1.1 * d, 12 * 1.1 * d};
    dom.periodic[0] = dom.periodic[1] = true;
    dem::ParticleStore p = gputest::jittered_lattice(20, 16, 12, d, 0.0, 0.0, 2);
    for (Vec3& x : p.x) x.x -= 0.55 * d, x.y += 0.55 * d;
    ok = check_case("periodic x y", dom, p, 0.2 * d) && ok;
  }
  {
    // 2 cells along x and 1 along y (cut-off 2.8 mm in a 6.6 mm x 4.4 mm section): the
    // periodic neighbours are the same cell or its one neighbour, each visited once.
    dem::Domain dom;
    dom.lo = {0, 0, 0};
    dom.hi = {3 * 1.1 * d, 2 * 1.1 * d, 10 * 1.1 * d};
    dom.periodic[0] = dom.periodic[1] = true;
    ok = check_case("periodic, 2 x 1 cells", dom,
                    gputest::jittered_lattice(3, 2, 10, d, 0.0, 0.0, 3), 0.3 * d) &&
         ok;
  }
  {
    // Large skin: many neighbours per row (more than the 64-entry touch mask).
    dem::Domain dom;
    dom.lo = {0, 0, 0};
    dom.hi = {12 * 1.1 * d, 12 * 1.1 * d, 12 * 1.1 * d};
    dom.periodic[2] = true;
    ok = check_case("skin 2 d, periodic z", dom,
                    gputest::jittered_lattice(12, 12, 12, d, 0.0, 0.0, 4), 2.0 * d) &&
         ok;
  }
  return ok ? 0 : 1;
}
