// The decomposed GPU path (cuda::DecomposedDeviceRun) against the CPU solver on the same
// ranks: the cases of test_device_agreement, run under mpirun on 1 and 2 ranks (ranks share
// the visible GPUs, local rank modulo their count). Every 500 steps up to 3000: gathered
// positions and velocities by gid, the floor force, and every pair's tangential spring by
// (gid, gid) with its sign (the host and the device store opposite sides of a pair). The
// tolerance is the one of test_device_agreement, measured in the run: a second CPU run from
// positions perturbed by 1e-11 d; while it is within 1e-3 d of the first, the GPU must be at
// least as close to the CPU as it is. Also checked: on 2 ranks the run has ghosts from the
// other rank and migrates particles, and the solver rebuilt on the host during the run.
// Exits 77 when no GPU is visible.
#include "decomposed_run.hpp"
#include "dem/gather.hpp"
#include "dem/solver.hpp"
#include "device_info.hpp"
#include "gpu_bed.hpp"
#include "parallel/node_rank.hpp"

#include <cstdio>
#include <mpi.h>

using namespace pstac;

namespace {

using gputest::spring_difference;
using gputest::SpringMap;
using gputest::springs;

void reduce_wall_forces(std::vector<Vec3>& f, MPI_Comm comm) {
  MPI_Allreduce(MPI_IN_PLACE, f.data(), static_cast<int>(3 * f.size()), MPI_DOUBLE, MPI_SUM, comm);
}

bool run_case(const gputest::Case& c, double d, int rank, int nranks) {
  const int segments = 6, seg_steps = 500;
  auto make = [&](bool perturb) {
    auto s =
        std::make_unique<dem::Solver>(MPI_COMM_WORLD, c.domain, c.materials, c.walls, c.settings);
    if (rank == 0) s->particles = c.particles; // rank 0 adds them; the first rebuild moves them
    if (perturb && rank == 0) gputest::perturb_positions(s->particles.x, d);
    return s;
  };
  auto cpu = make(false), ref = make(true), host = make(false);
  cuda::DecomposedDeviceRun gpu(*host);

  bool ok = true;
  int compared = 0;
  for (int s = 1; s <= segments; ++s) {
    for (int k = 0; k < seg_steps; ++k) cpu->step(), ref->step();
    gpu.step(seg_steps);
    gpu.pull();
    std::vector<Vec3> fg = gpu.local_wall_forces();
    reduce_wall_forces(fg, MPI_COMM_WORLD);
    const Vec3 fc = cpu->wall_forces()[0], fr_ = ref->wall_forces()[0];
    const SpringMap sc = springs(*cpu), sr = springs(*ref), sg = springs(*host);
    const dem::GatheredParticles a = dem::gather_owned(*cpu), b = dem::gather_owned(*ref),
                                 g = dem::gather_owned(*host);
    long ghosts = static_cast<long>(host->ghost_count()), migrated = host->migrated();
    MPI_Allreduce(MPI_IN_PLACE, &ghosts, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(MPI_IN_PLACE, &migrated, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    int pass = 1;
    if (rank == 0) {
      const gputest::Deviation dg = gputest::compare(a, g, d, c.domain);
      const gputest::Deviation dr = gputest::compare(a, b, d, c.domain);
      const double scale = std::max(norm(fc), 1e-300);
      const double ffg = norm(fc - fg[0]) / scale, ffr = norm(fc - fr_) / scale;
      const double spg = spring_difference(sc, sg), spr = spring_difference(sc, sr);
      const bool linear = dr.x < 1e-3;
      const char* verdict = "INFO";
      if (!dg.same_particles) {
        verdict = "FAIL";
        pass = 0;
      } else if (linear) {
        ++compared;
        pass = dg.x <= dr.x && dg.v <= dr.v && ffg <= std::max(ffr, 1e-12) &&
               spg <= std::max(spr, 1e-12);
        verdict = pass ? "PASS" : "FAIL";
      }
      std::printf("%s  decomposed gpu vs cpu, %d ranks, %s, %d steps: max |dx|/d = %.3e "
                  "(perturbed cpu %.3e), max |dv|/vmax = %.3e (%.3e), floor force %.3e (%.3e), "
                  "springs %.3e (%.3e)%s; particles %zu/%zu, host rebuilds %ld, ghosts "
                  "%ld, migrated %ld\n",
                  verdict, nranks, c.name, s * seg_steps, dg.x, dr.x, dg.v, dr.v, ffg, ffr, spg,
                  spr, linear ? "" : " [not compared: round-off has grown to the motion's size]",
                  g.size(), a.size(), gpu.host_rebuilds(), ghosts, migrated);
    }
    MPI_Bcast(&pass, 1, MPI_INT, 0, MPI_COMM_WORLD);
    ok = ok && pass;
    if (s == segments && nranks > 1 && (ghosts == 0 || migrated == 0)) {
      if (rank == 0)
        std::printf("FAIL  %s: no ghosts or no migration on %d ranks\n", c.name, nranks);
      ok = false;
    }
    if (s == segments && gpu.host_rebuilds() == 0) {
      if (rank == 0) std::printf("FAIL  %s: the solver never rebuilt during the run\n", c.name);
      ok = false;
    }
  }
  MPI_Bcast(&compared, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (compared < 2) {
    if (rank == 0)
      std::printf("FAIL  decomposed %s: only %d checkpoints before round-off saturates\n", c.name,
                  compared);
    ok = false;
  }
  return ok;
}

} // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, nranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &nranks);
  int devices = cuda::device_count();
  MPI_Allreduce(MPI_IN_PLACE, &devices, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  if (devices == 0) {
    if (rank == 0) std::printf("SKIP  no CUDA device visible\n");
    MPI_Finalize();
    return 77;
  }
  const int id = cuda::select_device_for_rank(parallel::node_local_rank(MPI_COMM_WORLD));
  if (rank == 0) std::printf("device (rank 0): %s\n", cuda::device_description(id).c_str());
  const double d = 2e-3;
  bool ok = run_case(gputest::slider_periodic_case(d), d, rank, nranks);
  ok = run_case(gputest::history_cylinder_case(d), d, rank, nranks) && ok;
  MPI_Finalize();
  return ok ? 0 : 1;
}
