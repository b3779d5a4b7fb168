// Bonded-avatar benchmark (issue 18: the avatar's time-step cost on the CPU and the GPU): a
// block of grains on a cubic lattice, each bonded to its six neighbours by parallel bonds
// (rotation on, slider contacts), at rest with small random velocities, so that no bond breaks.
// Steps per second on the GPU (DeviceDem with set_bonds), on the GPU without the bonds (their
// share of a step) and on one CPU core (dem::Solver with dem::BondSet), in the same run, at
// N = 1e3 (the point-load avatar's size), 1e5 and 1e6 (no CPU figure there: too slow).
// Writes a markdown table (--out) and prints it.
#include "dem/bonds.hpp"
#include "dem/contact/linear_normal.hpp"
#include "dem/solver.hpp"
#include "device_dem.hpp"
#include "device_info.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <mpi.h>
#include <random>
#include <string>
#include <vector>

using namespace pstac;

namespace {

constexpr double kD = 1.5e-3, kDt = 2e-6, kRatio = 1.08;

struct Block {
  dem::Domain domain;
  dem::ParticleStore particles;
};

Block lattice_block(long n_target) {
  const int n =
      std::max(2, static_cast<int>(std::lround(std::cbrt(static_cast<double>(n_target)))));
  const double s = 1.03 * kD;
  Block b;
  b.domain.lo = {-2 * s, -2 * s, -2 * s};
  b.domain.hi = {(n + 2) * s, (n + 2) * s, (n + 2) * s};
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::int64_t id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::size_t a = b.particles.add(id++, {(i + 0.5) * s, (j + 0.5) * s, (k + 0.5) * s},
                                              0.5 * kD * (1.0 + 0.02 * u(rng)), 2500.0, 0);
        b.particles.v[a] = Vec3{u(rng), u(rng), u(rng)} * 1e-4;
      }
  return b;
}

dem::MaterialTable material() {
  dem::MaterialTable t;
  t.materials.push_back({"grain", 2500.0, 0.0, 0.0});
  dem::PairParams p;
  p.kn_fixed = 1e3;
  p.restitution = 0.6;
  p.damping_ratio = dem::linear_damping_ratio(0.6);
  p.friction = 0.5;
  p.defined = true;
  t.pairs.push_back(p);
  return t;
}

dem::ParallelBondParams bond_params() {
  dem::ParallelBondParams pb;
  pb.modulus = 5e5;                               // k_n A about 600 N/m for these grains
  pb.tensile_strength = pb.shear_strength = 1e12; // nothing breaks
  return pb;
}

dem::SolverSettings settings() {
  dem::SolverSettings s;
  s.dt = kDt;
  s.gravity = {0, 0, 0};
  s.rotation = true;
  s.skin = 0.2 * kD;
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Row {
  long n = 0, bonds = 0;
  double gpu = 0.0, gpu_unbonded = 0.0, cpu = 0.0; // steps/s (cpu 0: not measured)
};

// Median of three timed stretches of `steps` steps, after a warm-up.
template <class Step> double steps_per_second(Step&& run, long steps) {
  run(std::max(10L, steps / 10));
  std::vector<double> r;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    run(steps);
    r.push_back(static_cast<double>(steps) / seconds_since(t0));
  }
  std::sort(r.begin(), r.end());
  return r[1];
}

Row measure(long n_target) {
  const Block blk = lattice_block(n_target);
  const dem::MaterialTable mt = material();
  const dem::SolverSettings ss = settings();
  const dem::ParallelBondParams pb = bond_params();
  // The bonds, formed once on the host (BondSet::bond), for both paths.
  dem::Solver cpu(MPI_COMM_SELF, blk.domain, mt, {}, ss);
  cpu.particles = blk.particles;
  auto set = std::make_unique<dem::BondSet>(blk.domain, mt, dem::BondParams{}, pb);
  dem::BondSet* bonds = set.get();
  cpu.add_contributor(std::move(set));
  bonds->bond(cpu.particles, kRatio);
  Row row;
  row.n = static_cast<long>(blk.particles.size());
  row.bonds = static_cast<long>(bonds->bonds().size());
  std::vector<cuda::DeviceDem::Bond> list;
  for (const dem::Bond& b : bonds->bonds()) list.push_back({b.lo, b.hi, b.state});

  cuda::DeviceSettings ds;
  ds.dt = ss.dt;
  ds.gravity = ss.gravity;
  ds.rotation = ss.rotation;
  ds.skin = ss.skin;
  const long gpu_steps = std::clamp(1000000000L / row.n, 200L, 20000L);
  for (const bool with_bonds : {true, false}) {
    cuda::DeviceDem dev(blk.domain, mt.pairs, mt.count(), {}, ds);
    dev.upload(blk.particles);
    if (with_bonds) dev.set_bonds(list, &pb);
    const double r = steps_per_second([&](long k) { dev.run(k); }, gpu_steps);
    (with_bonds ? row.gpu : row.gpu_unbonded) = r;
  }
  if (row.n <= 200000) {
    const long cpu_steps = std::clamp(20000000L / row.n, 20L, 20000L);
    row.cpu = steps_per_second(
        [&](long k) {
          for (long s = 0; s < k; ++s) cpu.step();
        },
        cpu_steps);
  }
  std::fprintf(stderr,
               "bonded block N=%ld (%ld bonds): GPU %.4g steps/s (%.4g without bonds), "
               "CPU %.4g steps/s\n",
               row.n, row.bonds, row.gpu, row.gpu_unbonded, row.cpu);
  return row;
}

} // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  std::string out;
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--out") out = argv[i + 1];
  if (cuda::device_count() == 0) {
    std::fprintf(stderr, "bond_bench: no CUDA device visible\n");
    MPI_Finalize();
    return 77;
  }
  const std::string card = cuda::device_description(0);
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  std::string md =
      "# Bonded-avatar benchmark on " + card + " (" + date + ")\n\n" +
      "Parallel bonds to the six lattice neighbours (rotation on, slider contacts), "
      "1.5 mm grains at rest, dt 2 us, double precision; the median of three timed "
      "stretches. CPU: one core of the same machine, dem::Solver with dem::BondSet.\n\n"
      "| N | bonds | GPU steps/s | GPU particle-steps/s | GPU without bonds | bonds' "
      "share of a GPU step | CPU steps/s (1 core) | GPU / CPU |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const long n : {1000L, 100000L, 1000000L}) {
    const Row r = measure(n);
    char line[512];
    std::snprintf(
        line, sizeof line, "| %ld | %ld | %.4g | %.3e | %.4g | %.0f%% | %s | %s |\n", r.n, r.bonds,
        r.gpu, r.gpu * r.n, r.gpu_unbonded, 100.0 * (1.0 - r.gpu / r.gpu_unbonded),
        r.cpu > 0 ? std::to_string(static_cast<long>(std::lround(r.cpu))).c_str() : "-",
        r.cpu > 0 ? (std::to_string(static_cast<int>(std::lround(r.gpu / r.cpu))) + "x").c_str()
                  : "-");
    md += line;
  }
  std::printf("%s", md.c_str());
  if (!out.empty()) {
    FILE* f = std::fopen(out.c_str(), "w");
    if (f) {
      std::fputs(md.c_str(), f);
      std::fclose(f);
    }
  }
  MPI_Finalize();
  return 0;
}
