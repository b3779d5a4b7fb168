// CPU vs GPU on a bonded block: 512 grains on a lattice, each bonded to its neighbours, thrown
// apart by an expansion (20 /s) and random velocities (up to 0.03 m/s), so that bonds stretch,
// shear and break. Two cases: the thesis' bonds with rotation off, and parallel bonds with rotation
// on (their moments act). dem::Solver with a dem::BondSet against DeviceDem::set_bonds(), compared
// every 200 steps up to 1000 with the yardstick of test_device_agreement.cpp (a CPU run from
// positions perturbed by 1e-11 d): while that run is within 1e-3 d of the first, the GPU must
// be at least as close to the CPU in positions and velocities, and its set of broken bonds may
// differ from the CPU's by no more bonds than the perturbed run's does. Where the sets are the
// same, each bond must break in the same step, at the same point (1e-9 d). The CPU run must
// break bonds in both modes for the case to count. Exits 77 when no GPU is visible.
#include "dem/bonds.hpp"
#include "dem/gather.hpp"
#include "dem/solver.hpp"
#include "device_dem.hpp"
#include "gpu_bed.hpp"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace pstac;

namespace {

using Key = std::pair<std::int64_t, std::int64_t>;

// 8 x 8 x 8 grains of diameter d (+-2 %) at spacing 1.03 d (no overlap at the start), centred at
// c, moving at rate (x - c) plus up to `shake` in each component.
dem::ParticleStore block(double d, const Vec3& c, double rate, double shake) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dem::ParticleStore p;
  const int n = 8;
  const double s = 1.03 * d;
  std::int64_t id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 x = c + Vec3{(i - 3.5) * s, (j - 3.5) * s, (k - 3.5) * s};
        const std::size_t a = p.add(id++, x, 0.5 * d * (1.0 + 0.02 * u(rng)), 2500.0, 0);
        p.v[a] = (x - c) * rate + Vec3{u(rng), u(rng), u(rng)} * shake;
      }
  return p;
}

struct BondCase {
  const char* name;
  bool parallel;
  dem::BondParams params;
  dem::ParallelBondParams pb;
};

struct Run {
  std::unique_ptr<dem::Solver> solver;
  dem::BondSet* bonds = nullptr;
};

Run cpu_run(const BondCase& bc, const dem::Domain& dom, const dem::MaterialTable& mt,
            const dem::SolverSettings& ss, const dem::ParticleStore& p) {
  Run r;
  r.solver = std::make_unique<dem::Solver>(MPI_COMM_SELF, dom, mt, std::vector<dem::Wall>{}, ss);
  r.solver->particles = p;
  auto set = bc.parallel ? std::make_unique<dem::BondSet>(dom, mt, bc.params, bc.pb)
                         : std::make_unique<dem::BondSet>(dom, mt, bc.params);
  r.bonds = set.get();
  r.solver->add_contributor(std::move(set));
  r.bonds->bond(r.solver->particles, 1.08);
  return r;
}

std::set<Key> keys_of(const std::vector<dem::Bond>& b) {
  std::set<Key> out;
  for (const dem::Bond& x : b) out.insert({x.lo, x.hi});
  return out;
}

std::size_t symmetric_difference(const std::set<Key>& a, const std::set<Key>& b) {
  std::size_t n = 0;
  for (const Key& k : a) n += !b.count(k);
  for (const Key& k : b) n += !a.count(k);
  return n;
}

bool run_case(const BondCase& bc) {
  const double d = 2e-3;
  dem::Domain dom;
  dom.lo = {0, 0, 0};
  dom.hi = {0.06, 0.06, 0.06};
  const dem::MaterialTable mt = gputest::one_material(dem::TangentialLaw::Slider, 1e3, 0.3);
  dem::SolverSettings ss;
  ss.dt = 2e-6;
  ss.gravity = {0, 0, 0};
  ss.rotation = bc.parallel;
  ss.skin = 0.2 * d;
  const dem::ParticleStore start = block(d, {0.03, 0.03, 0.03}, 20.0, 0.03);
  Run cpu = cpu_run(bc, dom, mt, ss, start);
  dem::ParticleStore perturbed = start;
  gputest::perturb_positions(perturbed.x, d);
  Run ref = cpu_run(bc, dom, mt, ss, perturbed);
  const std::set<Key> formed = keys_of(cpu.bonds->bonds());

  cuda::DeviceSettings ds;
  ds.dt = ss.dt;
  ds.gravity = ss.gravity;
  ds.rotation = ss.rotation;
  ds.skin = ss.skin;
  cuda::DeviceDem gpu(dom, mt.pairs, mt.count(), {}, ds);
  gpu.upload(start);
  std::vector<cuda::DeviceDem::Bond> list;
  for (const dem::Bond& b : cpu.bonds->bonds()) list.push_back({b.lo, b.hi, b.state});
  gpu.set_bonds(list, bc.parallel ? &bc.pb : nullptr);
  std::printf("%s: %zu grains, %zu bonds formed\n", bc.name, start.size(), formed.size());

  bool ok = formed.size() > 1000;
  int compared = 0;
  for (int s = 1; s <= 5; ++s) {
    for (int k = 0; k < 200; ++k) cpu.solver->step(), ref.solver->step();
    gpu.run(200);
    dem::ParticleStore g;
    gpu.download(g);
    std::vector<cuda::DeviceDem::Bond> intact;
    std::vector<cuda::DeviceDem::BondBreak> broken;
    gpu.download_bonds(intact, broken);
    const dem::ParticleStore mine = dem::owned_particles(*cpu.solver);
    const gputest::Deviation dg = gputest::compare(mine, g, d, dom);
    const gputest::Deviation dr = gputest::compare(mine, dem::owned_particles(*ref.solver), d, dom);
    std::set<Key> g_intact;
    for (const auto& b : intact) g_intact.insert({b.lo, b.hi});
    const std::set<Key> c_intact = keys_of(cpu.bonds->bonds());
    const std::size_t diff_g = symmetric_difference(c_intact, g_intact);
    const std::size_t diff_r = symmetric_difference(c_intact, keys_of(ref.bonds->bonds()));
    cpu.bonds->reduce(MPI_COMM_SELF);
    const dem::BondCounts cc = cpu.bonds->counts();
    long g_tension = 0;
    for (const auto& b : broken) g_tension += b.tension;
    // Break steps and points, where both broke the same bonds: sorted (step, point) lists.
    bool same_breaks = true;
    if (diff_g == 0) {
      std::vector<std::pair<long long, Vec3>> gb, cb;
      for (const auto& b : broken) gb.push_back({b.step, b.x});
      for (const dem::BondBreak& b : cpu.bonds->breaks())
        cb.push_back({std::llround(b.time / ss.dt), b.x});
      auto by_step = [](const auto& a, const auto& b) {
        return a.first < b.first || (a.first == b.first && a.second.x < b.second.x);
      };
      std::sort(gb.begin(), gb.end(), by_step);
      std::sort(cb.begin(), cb.end(), by_step);
      same_breaks = gb.size() == cb.size();
      for (std::size_t q = 0; same_breaks && q < gb.size(); ++q)
        same_breaks = gb[q].first == cb[q].first && norm(gb[q].second - cb[q].second) < 1e-9 * d;
    }
    const bool linear = dr.x < 1e-3;
    const char* verdict = "INFO";
    if (!dg.same_particles || intact.size() + broken.size() != formed.size()) {
      verdict = "FAIL";
      ok = false;
    } else if (linear) {
      ++compared;
      const bool pass = dg.x <= dr.x && dg.v <= dr.v && diff_g <= diff_r && same_breaks;
      verdict = pass ? "PASS" : "FAIL";
      ok = ok && pass;
    }
    std::printf(
        "%s  bonds cpu-vs-gpu %s, %d steps: max |dx|/d = %.3e (perturbed cpu %.3e), "
        "max |dv|/vmax = %.3e (%.3e); intact cpu %ld gpu %zu, broken in tension cpu %ld "
        "gpu %ld, in shear cpu %ld gpu %zu; bonds not in both %zu (perturbed cpu %zu)%s%s\n",
        verdict, bc.name, 200 * s, dg.x, dr.x, dg.v, dr.v, cc.intact, intact.size(),
        cc.broken_tension, g_tension, cc.broken_shear, broken.size() - g_tension, diff_g, diff_r,
        same_breaks ? "" : "; break steps or points differ",
        linear ? "" : " [not compared: round-off has grown to the motion's size]");
    if (s == 5 && !(cc.broken_tension > 0 && cc.broken_shear > 0)) {
      std::printf("FAIL  bonds %s: the CPU run must break bonds in tension and in shear\n",
                  bc.name);
      ok = false;
    }
  }
  const std::string what = std::string("bonds cpu-vs-gpu ") + bc.name;
  return gputest::enough_checkpoints(what.c_str(), compared) && ok;
}

} // namespace

int main(int argc, char** argv) {
  return gputest::gpu_test_main(argc, argv, [] {
    BondCase thesis{"thesis bonds, rotation off", false, {}, {}};
    thesis.params.strength_factor = 1.0; // breaks at 0.5 % of a diameter (delta_max 0.005)
    BondCase parallel{"parallel bonds, rotation on", true, {}, {}};
    parallel.pb.modulus = 5e5; // k_n A about 800 N/m, as the thesis bond's 0.8 x 1000
    parallel.pb.tensile_strength = 2.5e3;
    parallel.pb.shear_strength = 2.5e3;
    const bool a = run_case(thesis);
    return run_case(parallel) && a;
  });
}
