// CPU vs GPU on one deterministic case per contact model: ~3000 polydisperse spheres fall
// onto a floor and settle for 3000 steps (slider + rotation off in a box periodic in x and
// y; history + rotation on in a rotating cylindrical vessel). Positions, velocities and the
// force on the floor are compared by gid with dem::Solver's. Exits 77 when no GPU is visible.
//
// Why the tolerance: the two paths evaluate the same inline functions, but nvcc contracts
// a*b+c into fused multiply-adds and the CPU half list sums each particle's forces in a
// different order from the GPU's full list, so they differ by round-off (1e-16 relative) at
// the first step. A granular bed amplifies such differences (contacts open and close at
// slightly different steps). The test measures that amplification on the CPU alone, by
// rerunning the CPU from positions perturbed by 1e-13 d, and requires the GPU to stay
// within 1e-6 d, which is what the measured amplification allows (see docs/gpu.md);
// a wrong kernel (a missing term, a wrong history, a missed neighbour) gives differences of
// order 1e-3 d or more within a few hundred steps.
#include "dem/gather.hpp"
#include "dem/solver.hpp"
#include "device_dem.hpp"
#include "device_info.hpp"
#include "gpu_bed.hpp"

#include <cstdio>
#include <map>
#include <mpi.h>
#include <random>

using namespace pstac;

namespace {

struct Deviation {
  double x = 0.0, v = 0.0; // max |Δx| / d, max |Δv| / max |v|
  bool same_particles = true;
};

Deviation compare(const dem::ParticleStore& a, const dem::ParticleStore& b, double d) {
  Deviation dev;
  std::map<std::int64_t, std::size_t> where;
  for (std::size_t i = 0; i < b.size(); ++i) where[b.gid[i]] = i;
  dev.same_particles = a.size() == b.size();
  double vmax = 1e-300;
  for (const Vec3& v : a.v) vmax = std::max(vmax, norm(v));
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto it = where.find(a.gid[i]);
    if (it == where.end()) {
      dev.same_particles = false;
      continue;
    }
    dev.x = std::max(dev.x, norm(a.x[i] - b.x[it->second]) / d);
    dev.v = std::max(dev.v, norm(a.v[i] - b.v[it->second]) / vmax);
  }
  return dev;
}

struct Case {
  const char* name;
  dem::Domain domain;
  std::vector<dem::Wall> walls;
  dem::MaterialTable materials;
  dem::SolverSettings settings;
  dem::ParticleStore particles;
};

bool run_case(const Case& c, double d) {
  const int segments = 3, seg_steps = 1000;
  dem::Solver cpu(MPI_COMM_SELF, c.domain, c.materials, c.walls, c.settings);
  cpu.particles = c.particles;
  // The same case from positions perturbed by 1e-13 d: how far round-off alone carries.
  dem::Solver ref(MPI_COMM_SELF, c.domain, c.materials, c.walls, c.settings);
  ref.particles = c.particles;
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Vec3& x : ref.particles.x) x += Vec3{u(rng), u(rng), u(rng)} * (1e-13 * d);

  cuda::DeviceSettings ds;
  ds.dt = c.settings.dt;
  ds.gravity = c.settings.gravity;
  ds.rotation = c.settings.rotation;
  ds.skin = c.settings.skin;
  cuda::DeviceDem gpu(c.domain, c.materials.pairs, c.materials.count(), c.walls, ds);
  gpu.upload(c.particles);

  bool ok = true;
  for (int s = 1; s <= segments; ++s) {
    for (int k = 0; k < seg_steps; ++k) cpu.step(), ref.step();
    gpu.run(seg_steps);
    dem::ParticleStore g;
    gpu.download(g);
    // Owned particles only: the CPU store also holds ghost copies (periodic images).
    const dem::ParticleStore mine = dem::owned_particles(cpu);
    const Deviation dg = compare(mine, g, d);
    const Deviation dr = compare(mine, dem::owned_particles(ref), d);
    const Vec3 fc = cpu.wall_forces()[0], fg = gpu.wall_forces()[0];
    const double df = norm(fc - fg) / std::max(norm(fc), 1e-300);
    // Limit: 1e-6 d on positions; velocities and floor force within 1e-4 relative.
    const bool pass = dg.same_particles && dg.x <= 1e-6 && dg.v <= 1e-4 && df <= 1e-4;
    ok = ok && pass;
    std::printf("%s  cpu-vs-gpu %s after %d steps: max |dx|/d = %.3e (cpu-vs-perturbed-cpu "
                "%.3e), max |dv|/vmax = %.3e (%.3e), floor force rel. diff = %.3e, "
                "particles %zu/%zu, gpu builds %ld, cpu builds %ld\n",
                pass ? "PASS" : "FAIL", c.name, s * seg_steps, dg.x, dr.x, dg.v, dr.v, df, g.size(),
                mine.size(), gpu.stats().builds, cpu.neighbor_builds());
  }
  return ok;
}

} // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  if (cuda::device_count() == 0) {
    std::printf("SKIP  no CUDA device visible\n");
    MPI_Finalize();
    return 77;
  }
  std::printf("device: %s\n", cuda::device_description(0).c_str());
  const double d = 2e-3;
  bool ok = true;
  {
    Case c{"slider, rotation off, periodic x y", {}, {}, {}, {}, {}};
    c.domain.lo = {0, 0, 0};
    c.domain.hi = {12 * 1.1 * d, 12 * 1.1 * d, 40 * d};
    c.domain.periodic[0] = c.domain.periodic[1] = true;
    c.walls.push_back(gputest::plane({0, 0, 0}, {0, 0, 1}));
    c.materials = gputest::one_material(dem::TangentialLaw::Slider, 2000.0, 0.5);
    c.settings.dt = 1e-5;
    c.settings.rotation = false;
    c.settings.skin = 0.2 * 1.1 * d;
    c.particles = gputest::jittered_lattice(12, 12, 20, d, 0.2 * d, 0.05, 11);
    ok = run_case(c, d) && ok;
  }
  {
    Case c{"history, rotation on, rotating cylinder", {}, {}, {}, {}, {}};
    const double R = 11.5 * d, half = 7 * 1.1 * d;
    c.domain.lo = {-R - d, -R - d, 0};
    c.domain.hi = {R + d, R + d, 40 * d};
    c.walls.push_back(gputest::plane({0, 0, 0}, {0, 0, 1}));
    dem::Wall cyl;
    cyl.type = dem::WallType::CylinderInside;
    cyl.point = {0, 0, 0};
    cyl.axis = {0, 0, 1};
    cyl.radius = R;
    cyl.omega = 3.0;
    c.walls.push_back(cyl);
    c.materials = gputest::one_material(dem::TangentialLaw::History, 2000.0, 0.5);
    c.settings.dt = 1e-5;
    c.settings.rotation = true;
    c.settings.skin = 0.2 * 1.1 * d;
    c.particles = gputest::jittered_lattice(14, 14, 15, d, 0.2 * d, 0.05, 12);
    for (Vec3& x : c.particles.x) x.x -= half, x.y -= half;
    ok = run_case(c, d) && ok;
  }
  MPI_Finalize();
  return ok ? 0 : 1;
}
