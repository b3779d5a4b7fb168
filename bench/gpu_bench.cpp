// GPU benchmark: particle-steps/s of DeviceDem on dense beds of N particles for the thesis
// model (linear spring-dashpot + Coulomb slider, rotation off) and the tangential-history
// model (rotation on), the bytes per particle-step the kernels must move, the copy bandwidth
// measured in the same run and the fraction of it reached; plus the thesis' 1.3 M-particle
// rheometer-scale bed; the memory each model takes per particle (device and host) and the
// largest bed that fits; and DEM-Engine's comparison bed (--deme: Hertz-Mindlin, stated so
// that anyone can rerun it in DEM-Engine). Writes a markdown table (--out) and prints it.
#include "bandwidth.hpp"
#include "dem/contact/linear_normal.hpp"
#include "dem/contact/pair_setup.hpp"
#include "device_dem.hpp"
#include "device_info.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <malloc.h>
#include <random>
#include <string>
#include <vector>

using namespace pstac;

namespace {

struct Bed {
  dem::Domain domain;
  std::vector<dem::Wall> walls;
  dem::ParticleStore particles;
};

// FCC lattice (nearest distance 1.01 d, jitter ±0.01 d, random velocities up to 0.05 m/s):
// nx × ny conventional cells, periodic in x and y, nz cells high, on a floor. In a cylinder
// of radius `vessel` instead when vessel > 0 (closed box around it).
Bed fcc_bed(long n_target, double d, int nz, double vessel, unsigned seed) {
  Bed b;
  const double s = 1.01 * d, a = std::sqrt(2.0) * s;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  dem::Wall floor;
  floor.type = dem::WallType::Plane;
  floor.point = {0, 0, 0};
  floor.axis = {0, 0, 1};
  b.walls.push_back(floor);
  int nx;
  if (vessel > 0.0) {
    nx = static_cast<int>(2.0 * vessel / a) + 1;
    // Layers enough for n_target inside the circle (area fraction π/4 of the square).
    nz = static_cast<int>(std::ceil(n_target / (4.0 * nx * nx * 0.785 * 0.97)));
    b.domain.lo = {-vessel - d, -vessel - d, 0};
    b.domain.hi = {vessel + d, vessel + d, (nz + 2) * a};
    dem::Wall cyl;
    cyl.type = dem::WallType::CylinderInside;
    cyl.point = {0, 0, 0};
    cyl.axis = {0, 0, 1};
    cyl.radius = vessel;
    b.walls.push_back(cyl);
  } else {
    nx = std::max(2, static_cast<int>(std::lround(std::sqrt(n_target / (4.0 * nz)))));
    b.domain.lo = {0, 0, 0};
    b.domain.hi = {nx * a, nx * a, (nz + 2) * a};
    b.domain.periodic[0] = b.domain.periodic[1] = true;
  }
  std::int64_t id = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& q : basis) {
          if (vessel > 0.0 && id >= n_target) break;
          Vec3 x{(i + q[0] + 0.25) * a, (j + q[1] + 0.25) * a, (k + q[2]) * a + 0.51 * d};
          if (vessel > 0.0) {
            x.x -= vessel, x.y -= vessel;
            if (x.x * x.x + x.y * x.y > (vessel - 0.6 * d) * (vessel - 0.6 * d)) continue;
          }
          x += Vec3{u(rng), u(rng), u(rng)} * (0.01 * d);
          const std::size_t p = b.particles.add(id++, x, 0.5 * d, 2500.0, 0);
          b.particles.v[p] = Vec3{u(rng), u(rng), u(rng)} * 0.05;
        }
  return b;
}

struct Model {
  const char* name;
  dem::TangentialLaw tangential;
  bool rotation;
};

// Bytes the kernels must move per particle-step (each particle's data read or written once
// per kernel; neighbours' data counted as cache hits because particles are cell-sorted):
//   kick+drift (the previous step's second half kick and this step's first, then the
//               drift): reads flags 4, v 24, f 24, mass 8, x 24, x_build 24; writes v 24,
//               x 24 (156); with rotation also reads ω 24, torque 24, inertia 8, writes ω 24
//               (+80).
//   forces: reads x 24, v 24, radius 8, mass 8, material 4, flags 4, count 4, 4 per list
//           entry; writes f 24 (100 + 4E); with rotation reads ω 24 and writes torque 24
//           (+48); with history reads and writes the 8-byte touch mask (+16) and the
//           24-byte spring of each entry in contact (+48 C).
// E = list entries per particle, C = entries in contact per particle (both directions).
double bytes_per_particle_step(const Model& m, double E, double C) {
  double b = 156.0 + 100.0 + 4.0 * E;
  if (m.rotation) b += 128.0;
  if (m.tangential == dem::TangentialLaw::History) b += 16.0 + 48.0 * C;
  return b;
}

struct Result {
  std::string model;
  long n = 0;
  double rate = 0.0, spread = 0.0, E = 0.0, C = 0.0, bytes = 0.0, frac = 0.0;
  long steps = 0, builds = 0;
  // Memory once the run is under way (first build done): the device's free memory before
  // and after, and the process's heap in use (host copies, staging), per particle.
  double device_bytes = 0.0, host_bytes = 0.0;
  double free_before = 0.0; // device bytes free before the run's allocations
};

// Heap bytes this process holds in use (glibc's mallinfo2: small blocks and mmapped ones);
// unlike the resident set it grows with an allocation that reuses memory freed earlier.
double heap_bytes() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<double>(m.uordblks) + static_cast<double>(m.hblkhd);
}
Result measure(const Model& m, const Bed& bed, double d, double dt, long budget, double bw) {
  dem::PairParams p;
  p.tangential = m.tangential;
  p.restitution = 0.6;
  p.damping_ratio = dem::linear_damping_ratio(0.6);
  p.friction = 0.5;
  p.defined = true; // Kn from eq. 6.1 (v_max 0.02 m/s, Δ_max = 0.005 φ): the thesis model
  cuda::DeviceSettings st;
  st.dt = dt;
  st.rotation = m.rotation;
  st.skin = 0.2 * d;
  const double free0 = static_cast<double>(cuda::device_free_bytes());
  const double heap0 = heap_bytes();
  cuda::DeviceDem dev(bed.domain, {p}, 1, bed.walls, st);
  dev.upload(bed.particles);
  dev.run(200); // warm-up: first build, the bed starts to settle
  const long n = static_cast<long>(dev.size());
  const double dev_used = free0 - static_cast<double>(cuda::device_free_bytes());
  const double host_used = heap_bytes() - heap0;
  const long steps = std::max(30L, budget / n);
  const long seg = std::max(10L, steps / 3);
  std::vector<double> rates;
  const long builds0 = dev.stats().builds;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    dev.run(seg); // returns after the device finished (it reads the flags)
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rates.push_back(static_cast<double>(n) * seg / s);
  }
  std::sort(rates.begin(), rates.end());
  Result res;
  res.model = m.name;
  res.n = n;
  res.rate = rates[1];
  res.spread = (rates[2] - rates[0]) / rates[1];
  res.steps = 3 * seg;
  res.builds = dev.stats().builds - builds0;
  res.E = static_cast<double>(dev.stats().neighbor_entries) / n;
  res.C = static_cast<double>(dev.contact_entries()) / n;
  res.bytes = bytes_per_particle_step(m, res.E, res.C);
  res.frac = res.rate * res.bytes / bw;
  res.device_bytes = dev_used / n;
  res.host_bytes = host_used / n;
  res.free_before = free0;
  return res;
}

// DEM-Engine's comparison bed (issue 20, item 3): N spheres of d = 2 mm (2500 kg/m3) on a
// cubic lattice of `spacing` (2.1 mm), n x n x n with n the nearest cube root of N, at rest in
// a closed box (six planes, a half spacing from the outer centres) that they fall in under
// gravity.
Bed lattice_box_bed(long n_target, double d, double spacing) {
  Bed b;
  const int n =
      std::max(2, static_cast<int>(std::lround(std::cbrt(static_cast<double>(n_target)))));
  const double L = n * spacing;
  b.domain.lo = {0, 0, 0};
  b.domain.hi = {L, L, L};
  for (int a = 0; a < 3; ++a)
    for (const double side : {0.0, L}) {
      dem::Wall w;
      w.type = dem::WallType::Plane;
      Vec3 point{0, 0, 0}, normal{0, 0, 0};
      (a == 0 ? point.x : a == 1 ? point.y : point.z) = side;
      (a == 0 ? normal.x : a == 1 ? normal.y : normal.z) = side == 0.0 ? 1.0 : -1.0;
      w.point = point;
      w.axis = normal;
      b.walls.push_back(w);
    }
  std::int64_t id = 0;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        b.particles.add(id++, {(i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing},
                        0.5 * d, 2500.0, 0);
  return b;
}

// The DEM-Engine bed's run: Hertz-Mindlin (E = 10 MPa, nu = 0.3 for both spheres and walls;
// restitution 0.8 by Tsuji's damping, friction 0.3, Mindlin's tangential spring with a dashpot
// of the normal one's coefficient), rotation on, dt = 2 us, 2500 steps (0.005 s) of settling,
// then 1000 steps timed as one stretch.
Result measure_deme(const Bed& bed, double d, double bw) {
  dem::PairParams p;
  p.normal = dem::NormalLaw::Hertz;
  p.tangential = dem::TangentialLaw::History;
  p.restitution = 0.8;
  p.friction = 0.3;
  p.gt_ratio = 1.0;
  p.defined = true;
  dem::derive_pair_params(p, 10e6, 0.3, 10e6, 0.3);
  cuda::DeviceSettings st;
  st.dt = 2e-6;
  st.rotation = true;
  st.skin = 0.2 * d;
  const double free0 = static_cast<double>(cuda::device_free_bytes());
  cuda::DeviceDem dev(bed.domain, {p}, 1, bed.walls, st);
  dev.upload(bed.particles);
  dev.run(2500);
  const long n = static_cast<long>(dev.size());
  const long builds0 = dev.stats().builds;
  const auto t0 = std::chrono::steady_clock::now();
  dev.run(1000);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Result res;
  res.model = "DEM-Engine bed (Hertz-Mindlin, rotation on)";
  res.n = n;
  res.rate = static_cast<double>(n) * 1000.0 / s;
  res.steps = 1000;
  res.builds = dev.stats().builds - builds0;
  res.E = static_cast<double>(dev.stats().neighbor_entries) / n;
  res.C = static_cast<double>(dev.contact_entries()) / n;
  const Model hm{"Hertz-Mindlin", dem::TangentialLaw::History, true};
  res.bytes = bytes_per_particle_step(hm, res.E, res.C);
  res.frac = res.rate * res.bytes / bw;
  res.device_bytes = (free0 - static_cast<double>(cuda::device_free_bytes())) / n;
  res.free_before = free0;
  return res;
}

std::vector<long> parse_sizes(const char* s) {
  std::vector<long> out;
  std::string str(s);
  std::size_t pos = 0;
  while (pos < str.size()) {
    const std::size_t e = str.find(',', pos);
    out.push_back(static_cast<long>(std::stod(str.substr(pos, e - pos))));
    if (e == std::string::npos) break;
    pos = e + 1;
  }
  return out;
}

// Command-line options (usage in bench/README.md).
struct Options {
  std::vector<long> sizes = {100000, 300000, 1000000, 2000000, 4000000, 10000000};
  long budget = 3000000000L; // particle-steps per (model, N), about 2 s at the target rate
  std::string out_path;
  bool rheometer = true;
  std::vector<long> deme_sizes; // --deme 1e6,4e6: DEM-Engine's bed at these N
};

// False (after the usage line) for an unknown option.
bool parse_options(int argc, char** argv, Options& o) {
  bool deme_only = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--sizes" && i + 1 < argc)
      o.sizes = parse_sizes(argv[++i]);
    else if (a == "--budget" && i + 1 < argc)
      o.budget = static_cast<long>(std::stod(argv[++i]));
    else if (a == "--out" && i + 1 < argc)
      o.out_path = argv[++i];
    else if (a == "--no-rheometer")
      o.rheometer = false;
    else if (a == "--deme" && i + 1 < argc)
      o.deme_sizes = parse_sizes(argv[++i]);
    else if (a == "--deme-only")
      deme_only = true;
    else {
      std::fprintf(stderr, "usage: gpu_bench [--sizes 1e5,1e6] [--budget 3e9] [--out FILE.md] "
                           "[--no-rheometer] [--deme 1e6,4e6] [--deme-only]\n");
      return false;
    }
  }
  if (deme_only) {
    o.sizes.clear();
    o.rheometer = false;
  }
  return true;
}

const double kDiameter = 2e-3, kDt = 3e-5;
const Model kModels[] = {{"thesis (slider, rotation off)", dem::TangentialLaw::Slider, false},
                         {"history (spring, rotation on)", dem::TangentialLaw::History, true}};

// Phase "dense beds": both models at every N, then the thesis model at 1 M through the kernel
// compiled for every law (what a run mixing laws gets). Each row printed as it is measured, in
// case the run is cut short.
std::vector<Result> dense_beds(const Options& o, double bw) {
  std::vector<Result> results;
  for (const Model& m : kModels)
    for (long n : o.sizes) {
      const Bed bed = fcc_bed(n, kDiameter, 10, 0.0, 1);
      results.push_back(measure(m, bed, kDiameter, kDt, o.budget, bw));
      const Result& r = results.back();
      std::fprintf(stderr,
                   "%s N=%ld: %.3e particle-steps/s, E %.2f, C %.2f, %.0f B/particle-step, "
                   "%.1f%% of %.0f GB/s, %ld rebuilds in %ld steps\n",
                   m.name, r.n, r.rate, r.E, r.C, r.bytes, 100 * r.frac, bw / 1e9, r.builds,
                   r.steps);
    }
  for (long n : o.sizes)
    if (n == 1000000) {
      setenv("PSTAC_CUDA_GENERIC_LAWS", "1", 1);
      const Bed bed = fcc_bed(n, kDiameter, 10, 0.0, 1);
      results.push_back(measure(kModels[0], bed, kDiameter, kDt, o.budget, bw));
      results.back().model += ", generic kernel";
      unsetenv("PSTAC_CUDA_GENERIC_LAWS");
    }
  return results;
}

// Phase "DEM-Engine bed" at each --deme N.
std::vector<Result> deme_beds(const Options& o, double bw) {
  std::vector<Result> deme;
  for (long n : o.deme_sizes) {
    deme.push_back(measure_deme(lattice_box_bed(n, kDiameter, 2.1e-3), kDiameter, bw));
    const Result& r = deme.back();
    std::fprintf(stderr,
                 "DEM-Engine bed N=%ld: %.3e particle-steps/s (1000 steps, %.3f s), E %.2f, C "
                 "%.2f, %ld rebuilds, %.0f B/particle on the device\n",
                 r.n, r.rate, 1000.0 * r.n / r.rate, r.E, r.C, r.builds, r.device_bytes);
  }
  return deme;
}

// Phase "rheometer bed": 1.3 M spheres of 0.5 mm in a 50 mm vessel (the rheometer's size; the
// blade mesh is not on the device yet, so this is the dense bed alone).
Result rheometer_bed(const Options& o, double bw) {
  const double dr = 0.5e-3;
  const Bed bed = fcc_bed(1300000, dr, 0, 25e-3, 2);
  Result rheo = measure(kModels[0], bed, dr, kDt * 0.25, o.budget, bw);
  std::fprintf(stderr, "rheometer bed N=%ld: %.3e particle-steps/s\n", rheo.n, rheo.rate);
  return rheo;
}

// The markdown report of the phases' results.
class Report {
public:
  Report(const std::string& card, double bw) {
    char date[32];
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    md_ += "# GPU benchmark: dense beds on " + card + " (" + date + ")\n\n";
    add("Measured copy bandwidth (copy kernel, 2 GiB, read + write): %.0f GB/s. Double "
        "precision throughout.\n\n",
        bw / 1e9);
  }
  template <class... A> void add(const char* fmt, A... args) {
    char line[512];
    std::snprintf(line, sizeof line, fmt, args...);
    md_ += line;
  }
  void text(const std::string& t) { md_ += t; }
  void table(const std::vector<Result>& rows) {
    md_ += "| model | N | particle-steps/s | spread | steps timed | rebuilds | list "
           "entries/particle | contacts/particle | bytes/particle-step | bandwidth reached | "
           "fraction of copy bandwidth |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Result& r : rows)
      add("| %s | %ld | %.3e | %.1f%% | %ld | %ld | %.2f | %.2f | %.0f | %.0f GB/s | %.1f%% |\n",
          r.model.c_str(), r.n, r.rate, 100 * r.spread, r.steps, r.builds, r.E, r.C, r.bytes,
          r.rate * r.bytes / 1e9, 100 * r.frac);
  }
  // Memory: what the largest bed of each model took, and how many particles the free memory
  // would hold at that rate (fixed costs included in the rate, so this errs low).
  void memory(const std::vector<Result>& results) {
    text("\n## Memory per particle (after the first neighbour build)\n\n"
         "Device: the drop in free device memory (cudaMemGetInfo) over set-up, upload and the "
         "first 200 steps, over N; host: the growth of the process's heap in use (mallinfo2) "
         "over the same (the bed's own input copy, made before, not counted). Temporary buffers "
         "freed by then (the sort's) are not counted. Largest bed: the free device memory "
         "before the run over the device bytes per particle.\n\n"
         "| model | N | device bytes/particle | host bytes/particle | largest N on this card |\n"
         "|---|---|---|---|---|\n");
    for (const Model& m : kModels) {
      const Result* big = nullptr;
      for (const Result& r : results)
        if (r.model == m.name && (!big || r.n > big->n)) big = &r;
      if (!big || big->device_bytes <= 0.0) continue;
      add("| %s | %ld | %.0f | %.0f | %.3g |\n", big->model.c_str(), big->n, big->device_bytes,
          big->host_bytes, big->free_before / big->device_bytes);
      std::fprintf(stderr, "%s memory at N=%ld: %.0f B/particle on the device, %.0f on the host\n",
                   m.name, big->n, big->device_bytes, big->host_bytes);
    }
  }
  void deme(const std::vector<Result>& rows) {
    text("\n## DEM-Engine's comparison bed\n\n"
         "N spheres of 2 mm (2500 kg/m3, E = 10 MPa, nu = 0.3), Hertz-Mindlin with friction 0.3 "
         "and restitution 0.8 (Tsuji damping; Mindlin's tangential spring, its dashpot the "
         "normal one's coefficient), rotation on, on a cubic lattice of 2.1 mm (n x n x n) at "
         "rest in a closed box of six planes, falling under gravity; dt 2 us, 2500 steps "
         "(0.005 s) of settling, then 1000 steps timed as one stretch (host clock around "
         "DeviceDem::run). Generic-law kernel (Hertz). DEM-Engine itself: not timed in this "
         "run (docs/benchmarks.md says how).\n\n");
    table(rows);
  }
  void rheometer(const Result& rheo) {
    text("\n## Rheometer-scale bed (thesis: 1.3 M particles, 5.7e11 particle-steps, 43.75 h on "
         "a GTX 970)\n\nDense bed alone (the blade mesh is not on the device yet): 0.5 mm "
         "spheres in a 50 mm cylindrical vessel with a floor, thesis model.\n\n");
    table({rheo});
    add("\n%.0f steps/s at N = %ld: 5.7e11 particle-steps take %.1f min (thesis: 43.75 h on a "
        "GTX 970, %.0fx faster).\n",
        rheo.rate / rheo.n, rheo.n, 5.7e11 / rheo.rate / 60.0,
        43.75 * 3600.0 / (5.7e11 / rheo.rate));
  }
  // Prints the report and writes it to `path` (if given); false when it cannot be written.
  bool write(const std::string& path) const {
    std::printf("%s", md_.c_str());
    if (path.empty()) return true;
    FILE* f = std::fopen(path.c_str(), "w");
    if (!f) {
      std::fprintf(stderr, "gpu_bench: cannot write %s\n", path.c_str());
      return false;
    }
    std::fputs(md_.c_str(), f);
    std::fclose(f);
    return true;
  }

private:
  std::string md_;
};

} // namespace

// Phases: options, the card and its copy bandwidth, the DEM-Engine bed, the dense beds, the
// rheometer-scale bed, the report.
int main(int argc, char** argv) {
  Options o;
  if (!parse_options(argc, argv, o)) return 2;
  if (cuda::device_count() == 0) {
    std::fprintf(stderr, "gpu_bench: no CUDA device visible\n");
    return 77;
  }
  const std::string card = cuda::device_description(0);
  const double bw = cuda::copy_bandwidth(std::size_t{2} << 30);
  std::fprintf(stderr, "%s: copy bandwidth %.0f GB/s\n", card.c_str(), bw / 1e9);
  const std::vector<Result> deme = deme_beds(o, bw);
  const std::vector<Result> results = dense_beds(o, bw);
  Report report(card, bw);
  report.table(results);
  if (!deme.empty()) report.deme(deme);
  report.memory(results);
  if (o.rheometer) report.rheometer(rheometer_bed(o, bw));
  return report.write(o.out_path) ? 0 : 1;
}
