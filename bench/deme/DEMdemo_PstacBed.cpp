// pstac's DEM-Engine comparison bed (issue 20), written against DEM-Engine's public API so that
// the same work runs in both codes (bench/gpu_bench --deme runs it in pstac): N spheres of
// d = 2 mm (2500 kg/m3, E = 10 MPa, nu = 0.3), Hertz-Mindlin with friction 0.3 and restitution
// 0.8, on a cubic lattice of 2.1 mm (n x n x n, n the nearest cube root of N) at rest in a
// closed box (DEM-Engine's bounding planes "all", at the lattice's half spacing), falling under
// gravity; dt 2 us, 0.005 s (2500 steps) of settling, then 1000 steps timed as one stretch
// (host clock around DoDynamicsThenSync). Built inside DEM-Engine's demo folder by
// scripts/bench-deme (DEM-Engine is fetched, never committed). Prints one line per N:
//   deme N=<N> steps=1000 seconds=<s> rate=<particle-steps/s>
// and, as it goes, each phase with its wall time, flushed at once (a run cut off by a time limit
// still shows where it was). argv[2]: DEM-Engine's verbosity (default INFO).
#include <DEM/API.h>
#include <DEM/HostSideHelpers.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

using namespace deme;

namespace {
// Wall time since the program started, printed with each phase and flushed (stdout is a pipe).
void phase(const char* what) {
  static const auto start = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("deme phase %-28s %8.2f s\n", what, s);
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // DEM-Engine's own messages too, line by line
  const long n_target = argc > 1 ? std::atol(argv[1]) : 1000000;
  const int n = static_cast<int>(std::lround(std::cbrt(static_cast<double>(n_target))));
  const double d = 2e-3, r = 0.5 * d, spacing = 2.1e-3, L = n * spacing, dt = 2e-6;

  const char* verbosity = argc > 2 ? argv[2] : "INFO";
  phase("start");
  DEMSolver sim;
  sim.SetVerbosity(verbosity);
  phase("solver constructed");
  sim.UseFrictionalHertzianModel();
  auto mat = sim.LoadMaterial({{"E", 1e7}, {"nu", 0.3}, {"CoR", 0.8}, {"mu", 0.3}, {"Crr", 0.0}});
  sim.InstructBoxDomainDimension({0.0f, static_cast<float>(L)}, {0.0f, static_cast<float>(L)},
                                 {0.0f, static_cast<float>(L)});
  sim.InstructBoxDomainBoundingBC("all", mat);
  const double mass = 2500.0 * 4.0 / 3.0 * PI * r * r * r;
  auto sphere = sim.LoadSphereType(mass, r, mat);
  std::vector<float3> xyz;
  xyz.reserve(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        xyz.push_back(make_float3((i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing));
  sim.AddClumps(sphere, xyz);
  phase("spheres added");
  sim.SetInitTimeStep(dt);
  sim.SetGravitationalAcceleration(make_float3(0, 0, -9.81));
  // The largest speed the bed reaches (it falls for 7 ms: under 0.1 m/s); DEM-Engine sizes its
  // contact margins from it.
  sim.SetMaxVelocity(1.0);
  sim.Initialize();
  phase("initialised (kernels JIT-built)");
  sim.DoDynamicsThenSync(2500 * dt);
  phase("settled 2500 steps");
  const auto t0 = std::chrono::steady_clock::now();
  sim.DoDynamicsThenSync(1000 * dt);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double count = static_cast<double>(xyz.size());
  phase("timed 1000 steps");
  std::printf("deme N=%.0f steps=1000 seconds=%.4f rate=%.4e\n", count, s, count * 1000.0 / s);
  return 0;
}
