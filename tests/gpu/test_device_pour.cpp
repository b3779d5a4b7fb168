// CPU vs GPU for a pour: the steps that insert a batch run on the host solver and the state
// goes back to the device with every pair and wall spring. Tangential history, rotation on:
// a bed of ~580 spheres (jittered lattice) on a floor, in a box of four side walls, with 100
// spheres poured every 200 steps from above (1500 in all over the 3000 steps). Run through
// the production path (select_backend) with backend "cuda" (single-rank CudaStepper) and
// "cuda-decomposed" (host rebuilds), compared with dem::Solver every 500 steps by gid:
// positions, velocities, the floor force and (after hand_back, which leaves the device
// stepping on) every pair's spring with its sign.
//
// Tolerance as in test_device_agreement.cpp (which explains it): the yardstick is a second
// CPU run from positions perturbed by 1e-11 d; at every checkpoint where it is within 1e-3 d
// of the first, the GPU must be at least as close. A lost spring at an insertion step (the
// state going to the host and back) shows at once as a spring difference of order 1 and a
// velocity difference far above the yardstick. Exits 77 when no GPU is visible.
#include "dem/gather.hpp"
#include "dem/solver.hpp"
#include "gpu_bed.hpp"
#include "scenarios/dem_device.hpp"

#include <cstdio>
#include <memory>
#include <mpi.h>
#include <string>

using namespace pstac;

namespace {

constexpr double d = 2e-3;

struct PourCase {
  dem::Domain domain;
  std::vector<dem::Wall> walls;
  dem::MaterialTable materials;
  dem::SolverSettings settings;
  dem::ParticleStore bed;
  dem::InsertSpec pour;
};

PourCase pour_case() {
  PourCase c;
  const double L = 14 * 1.1 * d;
  c.domain.lo = {0, 0, 0};
  c.domain.hi = {L, L, 40 * d};
  c.walls.push_back(gputest::plane({0, 0, 0}, {0, 0, 1}));
  c.walls.push_back(gputest::plane({0, 0, 0}, {1, 0, 0}));
  c.walls.push_back(gputest::plane({L, 0, 0}, {-1, 0, 0}));
  c.walls.push_back(gputest::plane({0, 0, 0}, {0, 1, 0}));
  c.walls.push_back(gputest::plane({0, L, 0}, {0, -1, 0}));
  c.materials = gputest::one_material(dem::TangentialLaw::History, 2000.0, 0.5);
  c.settings.dt = 1e-5;
  c.settings.rotation = true;
  c.settings.skin = 0.2 * 1.1 * d;
  c.bed = gputest::jittered_lattice(12, 12, 4, d, 0.2 * d, 0.05, 31);
  for (Vec3& x : c.bed.x) x.x += 1.1 * d, x.y += 1.1 * d;
  c.pour.mode = dem::InsertSpec::Mode::Pour;
  c.pour.region = dem::Region::box({d, d, 8 * d}, {L - d, L - d, 14 * d});
  c.pour.sizes = dem::SizeDistribution::mono(d);
  c.pour.density = 2500.0;
  c.pour.count = 1500;
  c.pour.interval = 200 * c.settings.dt;
  c.pour.rate = 100.0 / c.pour.interval;
  c.pour.start = 100 * c.settings.dt;
  c.pour.velocity = {0.0, 0.0, -0.2};
  c.pour.seed = 5;
  return c;
}

std::unique_ptr<dem::Solver> make_solver(const PourCase& c, const dem::ParticleStore& bed) {
  auto s = std::make_unique<dem::Solver>(MPI_COMM_SELF, c.domain, c.materials, c.walls, c.settings);
  // The bed's gids are 0 .. n-1: the pour's ids follow them.
  s->restore(bed, {}, {}, 0.0, 0, static_cast<std::int64_t>(bed.size()), 0);
  s->add_inserter(c.pour);
  s->insert_due();
  return s;
}

bool run(const char* backend) {
  const PourCase c = pour_case();
  auto cpu = make_solver(c, c.bed);
  dem::ParticleStore perturbed = c.bed;
  gputest::perturb_positions(perturbed.x, d);
  auto ref = make_solver(c, perturbed);
  auto gsolver = make_solver(c, c.bed);
  std::unique_ptr<scenarios::DeviceStepper> gpu =
      scenarios::select_backend(backend, *gsolver, MPI_COMM_SELF, false);

  const int segments = 6, seg_steps = 500;
  bool ok = true;
  int compared = 0;
  for (int s = 1; s <= segments; ++s) {
    for (int k = 0; k < seg_steps; ++k) cpu->step(), ref->step();
    gpu->step(seg_steps);
    const dem::ParticleStore mine = dem::owned_particles(*cpu);
    const gputest::Deviation dg = gputest::compare(mine, gpu->particles(), d, cpu->domain());
    const gputest::Deviation dr =
        gputest::compare(mine, dem::owned_particles(*ref), d, cpu->domain());
    const Vec3 fc = cpu->wall_forces()[0];
    const double scale = std::max(norm(fc), 1e-300);
    const double fg = norm(fc - gpu->wall_forces()[0]) / scale;
    const double fr = norm(fc - ref->wall_forces()[0]) / scale;
    // The springs as the solver holds them after hand_back (the device steps on after it).
    gpu->hand_back(*gsolver);
    const gputest::SpringMap sc = gputest::springs(*cpu);
    const double sg = gputest::spring_difference(sc, gputest::springs(*gsolver));
    const double sr = gputest::spring_difference(sc, gputest::springs(*ref));
    const bool linear = dr.x < 1e-3;
    bool pass = dg.same_particles;
    if (linear) {
      ++compared;
      pass = pass && dg.x <= dr.x && dg.v <= dr.v && fg <= std::max(fr, 1e-12) &&
             sg <= std::max(sr, 1e-12);
    }
    ok = ok && pass;
    std::printf("%s  pour, backend %s, %d steps: max |dx|/d = %.3e (perturbed cpu %.3e), max "
                "|dv|/vmax = %.3e (%.3e), floor force %.3e (%.3e), springs %.3e (%.3e); "
                "particles %zu/%zu, host steps %ld%s\n",
                !pass ? "FAIL" : (linear ? "PASS" : "INFO"), backend, s * seg_steps, dg.x, dr.x,
                dg.v, dr.v, fg, fr, sg, sr, gpu->particles().size(), mine.size(), gpu->host_steps(),
                linear ? "" : " [not compared: round-off has grown to the motion's size]");
  }
  const std::string what = std::string("pour, backend ") + backend;
  return gputest::enough_checkpoints(what.c_str(), compared) && ok;
}

} // namespace

int main(int argc, char** argv) {
  return gputest::gpu_test_main(argc, argv, [] {
    const bool single = run("cuda");
    return run("cuda-decomposed") && single;
  });
}
