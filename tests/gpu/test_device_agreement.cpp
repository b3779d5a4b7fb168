// CPU vs GPU on one deterministic case per contact model: ~3000 polydisperse spheres fall
// onto a floor and settle (slider + rotation off in a box periodic in x and y; history +
// rotation on in a rotating cylindrical vessel). Positions, velocities, the force on the
// floor and every pair's tangential spring (by gid pair, with its sign, as
// DeviceDem::download_histories hands them to the solver) are compared with dem::Solver's
// every 500 steps up to 3000. Exits 77 when no GPU is visible.
//
// The tolerance. Both paths evaluate the same inline functions, but nvcc contracts a*b+c
// into fused multiply-adds and today's CPU half list sums forces in another order than the
// GPU's full list: they differ by round-off at every step. A falling, colliding bed is
// chaotic: measured on the CPU alone (2026-12-12), initial positions perturbed by 1e-13 d
// end up 5e-7 d apart after 1000 steps and 1e-2 d after 2000 (slider case), so no fixed
// tolerance holds "after a few thousand steps". The yardstick is therefore measured in the
// test: a second CPU run from positions perturbed by 1e-11 d (a hundred times the round-off
// the two paths inject over the run). At every checkpoint where that run is still within
// 1e-3 d of the first (before round-off has grown to the size of the motion), the GPU must
// be at least as close to the CPU as the perturbed CPU run is, in positions, velocities
// and floor force; later checkpoints are printed only. At least the first two checkpoints
// must be compared. A wrong kernel (a missing term, a wrong history, a missed neighbour)
// is 1e-3 d or more off within a few hundred steps.
#include "dem/gather.hpp"
#include "dem/solver.hpp"
#include "device_dem.hpp"
#include "device_info.hpp"
#include "gpu_bed.hpp"

#include <cstdio>
#include <mpi.h>
#include <string>

using namespace pstac;

namespace {

using gputest::compare;
using gputest::Deviation;

using gputest::Case;

bool run_case(const Case& c, double d) {
  const int segments = 6, seg_steps = 500;
  dem::Solver cpu(MPI_COMM_SELF, c.domain, c.materials, c.walls, c.settings);
  cpu.particles = c.particles;
  // The yardstick: the same case from positions perturbed by 1e-11 d.
  dem::Solver ref(MPI_COMM_SELF, c.domain, c.materials, c.walls, c.settings);
  ref.particles = c.particles;
  gputest::perturb_positions(ref.particles.x, d);

  cuda::DeviceSettings ds;
  ds.dt = c.settings.dt;
  ds.gravity = c.settings.gravity;
  ds.rotation = c.settings.rotation;
  ds.skin = c.settings.skin;
  cuda::DeviceDem gpu(c.domain, c.materials.pairs, c.materials.count(), c.walls, ds);
  gpu.upload(c.particles);

  bool ok = true;
  int compared = 0;
  for (int s = 1; s <= segments; ++s) {
    for (int k = 0; k < seg_steps; ++k) cpu.step(), ref.step();
    gpu.run(seg_steps);
    dem::ParticleStore g;
    gpu.download(g);
    // Owned particles only: the CPU store also holds ghost copies (periodic images).
    const dem::ParticleStore mine = dem::owned_particles(cpu);
    const Deviation dg = compare(mine, g, d, c.domain);
    const Deviation dr = compare(mine, dem::owned_particles(ref), d, c.domain);
    const Vec3 fc = cpu.wall_forces()[0];
    const double scale = std::max(norm(fc), 1e-300);
    const double fg = norm(fc - gpu.wall_forces()[0]) / scale;
    const double fr = norm(fc - ref.wall_forces()[0]) / scale;
    // Pair springs by (gid, gid) with their sign, handed back as the solver stores them.
    dem::ContactRows rows;
    std::vector<dem::ContactHistory> wall_springs;
    gpu.download_histories(rows, wall_springs);
    const gputest::SpringMap sc = gputest::springs(cpu), sr = gputest::springs(ref);
    const double sg_diff = gputest::spring_difference(sc, gputest::springs(g.gid, rows));
    const double sr_diff = gputest::spring_difference(sc, sr);
    const bool linear = dr.x < 1e-3;
    const char* verdict = "INFO";
    if (!dg.same_particles) {
      verdict = "FAIL";
      ok = false;
    } else if (linear) {
      ++compared;
      const bool pass = dg.x <= dr.x && dg.v <= dr.v && fg <= std::max(fr, 1e-12) &&
                        sg_diff <= std::max(sr_diff, 1e-12);
      verdict = pass ? "PASS" : "FAIL";
      ok = ok && pass;
    }
    std::printf("%s  cpu-vs-gpu %s, %d steps: max |dx|/d = %.3e (perturbed cpu %.3e), "
                "max |dv|/vmax = %.3e (%.3e), floor force rel. diff = %.3e (%.3e), springs %.3e "
                "(%.3e)%s; "
                "particles %zu/%zu, builds gpu %ld cpu %ld\n",
                verdict, c.name, s * seg_steps, dg.x, dr.x, dg.v, dr.v, fg, fr, sg_diff, sr_diff,
                linear ? "" : " [not compared: round-off has grown to the motion's size]", g.size(),
                mine.size(), gpu.stats().builds, cpu.neighbor_builds());
  }
  const std::string what = std::string("cpu-vs-gpu ") + c.name;
  return gputest::enough_checkpoints(what.c_str(), compared) && ok;
}

} // namespace

int main(int argc, char** argv) {
  return gputest::gpu_test_main(argc, argv, [] {
    const double d = 2e-3;
    const bool slider = run_case(gputest::slider_periodic_case(d), d);
    return run_case(gputest::history_cylinder_case(d), d) && slider;
  });
}
