// Rank independence: the same DEM case on MPI_COMM_WORLD and, in the same process, on
// MPI_COMM_SELF (the serial reference) must give the same particles after 2000 steps.
#include "dem/gather.hpp"
#include "dem/solver.hpp"
#include "dem/timestep.hpp"
#include "dem_case.hpp"
#include "ensure_mpi.hpp"
#include "pstac_catch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <unordered_map>
#include <vector>

using namespace pstac;
using namespace pstac::dem;
using namespace pstac::dem::testcase;

TEST_CASE("DEM results do not depend on the rank count", "[mpi][dem][rank]") {
  const int steps = 2000;
  for (Case c : {Case::Slider, Case::History, Case::Hertz}) {
    INFO(name(c) << " on " << world_size() << " ranks");
    auto ref = build(MPI_COMM_SELF, c);
    auto par = build(MPI_COMM_WORLD, c);
    const std::int64_t start_count = ref->particle_count();
    REQUIRE(start_count == 300);
    REQUIRE(par->particle_count() == start_count);
    for (int k = 0; k < steps; ++k) {
      ref->step();
      par->step();
    }

    // The case does what it should: pours, loses particles through the top, rotates.
    CHECK(ref->lost() > 0);
    CHECK_FALSE(ref->inserting());
    CHECK(ref->pair_entries() > 400u);
    CHECK(ref->ghost_count() > 0u); // periodic images along x
    double wmax = 0.0;
    for (const std::int32_t i : ref->owned_indices())
      wmax = std::max(wmax, norm(ref->particles.w[i]));
    CHECK(wmax > 0.0);

    // Same particles: count, losses, ids and total mass exactly.
    CHECK(par->particle_count() == ref->particle_count());
    CHECK(ref->particle_count() == 360 - ref->lost());
    CHECK(static_cast<std::int64_t>(ref->owned_count()) == ref->particle_count());
    CHECK(par->lost() == ref->lost());
    CHECK(par->neighbor_builds() == ref->neighbor_builds());
    CHECK(summed(*par, static_cast<long>(par->pair_entries())) ==
          static_cast<long>(ref->pair_entries()));
    CHECK(total_mass(*par) == total_mass(*ref));
    CHECK(summed(*par, static_cast<long>(par->owned_count())) == ref->particle_count());
    if (world_size() > 1) {
      // The case crosses ranks: ghosts exist and particles moved between owners.
      CHECK(summed(*par, static_cast<long>(par->ghost_count())) > 0);
      CHECK(summed(*par, par->migrated()) > 0);
    }

    // Same state: position, velocity and spin of every particle, wherever it is owned.
    const Comparison cmp = compare(*par, *ref);
    CHECK(summed(*par, cmp.missing) == 0);
    CHECK(cmp.max_dx <= 1e-9);
    CHECK(cmp.max_dv <= 1e-9);
    long differ = 0;
    MPI_Allreduce(&cmp.differ, &differ, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    double max_dx = 0.0;
    MPI_Allreduce(&cmp.max_dx, &max_dx, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    if (world_rank() == 0)
      std::printf("rank independence, %s, %d ranks: %zu particles, %ld lost, %ld neighbour "
                  "builds; max |dx|/L = %.3g; %s\n",
                  name(c), world_size(), static_cast<std::size_t>(ref->particle_count()),
                  ref->lost(), ref->neighbor_builds(), max_dx,
                  differ == 0 ? "bitwise identical"
                              : (std::to_string(differ) + " particles differ in bits").c_str());

    // Global energies agree up to the summation order of the reduction.
    const Solver::Energies ep = par->energies(), er = ref->energies();
    CHECK(ep.translational == Approx(er.translational).epsilon(1e-12));
    CHECK(ep.rotational == Approx(er.rotational).epsilon(1e-12));
    CHECK(ep.gravitational == Approx(er.gravitational).epsilon(1e-12));
    CHECK(par->max_speed() == ref->max_speed());
    const auto fp = par->wall_forces(), fr = ref->wall_forces();
    REQUIRE(fp.size() == fr.size());
    for (std::size_t w = 0; w < fp.size(); ++w)
      CHECK(norm(fp[w] - fr[w]) <= 1e-12 * (norm(fr[w]) + 1e-30));
  }
}
