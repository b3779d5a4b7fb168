// Bonds across ranks: a bonded block of grains (periodic across y, so bonds also cross the
// periodic boundary) torn apart in tension and shear on MPI_COMM_WORLD must break the same
// bonds in the same steps as the serial reference and leave every grain where the reference
// leaves it, bit for bit, while grains and their bonds migrate between ranks.
#include "dem/bonds.hpp"
#include "dem/solver.hpp"
#include "dem_case.hpp"
#include "ensure_mpi.hpp"
#include "io/checkpoint.hpp"
#include "pstac_catch.hpp"
#include "scratch_dir.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

using namespace pstac;
using namespace pstac::dem;
using namespace pstac::dem::testcase;

namespace {

constexpr double kR = 0.25e-3, kRho = 2650.0, kSpacing = 1.04 * 2.0 * kR;
constexpr int kNx = 14, kNy = 6, kNz = 6;

MaterialTable rock() {
  MaterialTable t;
  t.materials.push_back({"sandstone", kRho, 0.0, 0.3});
  PairParams p;
  p.restitution = 0.8;
  p.damping_ratio = damping_ratio(0.8);
  p.friction = 0.3;
  p.v_max = 0.05;
  p.delta_max_ratio = 0.005;
  p.defined = true;
  t.pairs.assign(1, p);
  return t;
}

struct Bonded {
  std::unique_ptr<Solver> solver;
  BondSet* bonds = nullptr;
};

// The solver with an empty bond set (what a restart starts from).
Bonded make_solver(MPI_Comm comm) {
  Domain d;
  d.lo = {-1e-3, 0, -1e-3};
  d.hi = {kNx * kSpacing + 1e-3, kNy * kSpacing, kNz * kSpacing + 1e-3};
  d.periodic[1] = true;
  SolverSettings s;
  s.gravity = {0, 0, 0};
  s.rotation = false; // the thesis' grains
  s.skin = 0.2 * kR;
  s.dt = 2e-7;
  Bonded b;
  b.solver = std::make_unique<Solver>(comm, d, rock(), std::vector<Wall>{}, s);
  BondParams bp; // table 10.1: gamma 0.8, lambda 20
  bp.damping_ratio = 0.1;
  auto set = std::make_unique<BondSet>(d, rock(), bp);
  b.bonds = set.get();
  b.solver->add_contributor(std::move(set));
  return b;
}

// The block, bonded and set moving.
Bonded build(MPI_Comm comm) {
  Bonded b = make_solver(comm);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0)
    for (int ix = 0; ix < kNx; ++ix)
      for (int iy = 0; iy < kNy; ++iy)
        for (int iz = 0; iz < kNz; ++iz)
          b.solver->particles.add(
              (ix * kNy + iy) * kNz + iz,
              {(ix + 0.5) * kSpacing, (iy + 0.5) * kSpacing, (iz + 0.5) * kSpacing}, kR, kRho, 0);
  b.solver->step(); // distributes the grains and makes the ghosts
  b.bonds->bond(b.solver->particles, 1.1);
  // Pull the halves apart along x and shear them along z, by each grain's lattice position.
  auto& P = b.solver->particles;
  for (const std::int32_t i : b.solver->owned_indices()) {
    const int ix = static_cast<int>(P.gid[i] / (kNy * kNz));
    const double side = ix < kNx / 2 ? -1.0 : 1.0;
    P.v[i] = {0.6 * side, 0.0, 0.3 * side * (1.0 + 0.1 * (P.gid[i] % 5))};
  }
  return b;
}

// Steps the serial reference and the parallel run together, then checks that the parallel
// run's bond counts are the reference's; returns the reference's.
BondCounts step_alike(Bonded& ref, Bonded& par, int steps) {
  for (int k = 0; k < steps; ++k) {
    ref.solver->step();
    par.solver->step();
  }
  ref.bonds->reduce(MPI_COMM_SELF);
  par.bonds->reduce(MPI_COMM_WORLD);
  const BondCounts a = ref.bonds->counts(), b = par.bonds->counts();
  CHECK(b.intact == a.intact);
  CHECK(b.broken_tension == a.broken_tension);
  CHECK(b.broken_shear == a.broken_shear);
  return a;
}

} // namespace

TEST_CASE("bonds break alike on any rank count and migrate with their grains",
          "[mpi][dem][bonds]") {
  ensure_mpi();
  Bonded ref = build(MPI_COMM_SELF), par = build(MPI_COMM_WORLD);
  ref.bonds->reduce(MPI_COMM_SELF);
  par.bonds->reduce(MPI_COMM_WORLD);
  const long formed = ref.bonds->counts().intact;
  // Simple cubic at 1.04 diameters, reach 1.1: the 6 face neighbours only; y is periodic (its
  // boundary bonded across), x and z are not.
  CHECK(formed == 3L * kNx * kNy * kNz - kNy * kNz - kNx * kNy);
  CHECK(par.bonds->counts().intact == formed);
  // The block tears (some bonds break, not all), and both runs agree bond for bond.
  const BondCounts a = step_alike(ref, par, 3000);
  CHECK(a.broken_tension + a.broken_shear > 0);
  CHECK(a.intact > 0);
  CHECK(a.intact + a.broken_tension + a.broken_shear == formed);
  const Comparison cmp = compare(*par.solver, *ref.solver);
  CHECK(summed(*par.solver, cmp.missing) == 0);
  const long differ = summed(*par.solver, cmp.differ);
  CHECK(differ == 0);
  if (world_size() > 1) CHECK(summed(*par.solver, par.solver->migrated()) > 0);
  if (world_rank() == 0)
    std::printf("bonds, %d ranks: %ld formed, %ld intact, %ld broken in tension, %ld in shear; "
                "%ld grains differ in bits\n",
                world_size(), formed, a.intact, a.broken_tension, a.broken_shear, differ);
}

TEST_CASE("bonds survive a checkpoint and a restart on another rank count",
          "[mpi][dem][bonds][checkpoint]") {
  ensure_mpi();
  // The block is torn by step 1200: the break counts travel in the checkpoint too.
  const int before = 1200, after = 1800;
  const std::string folder = "bonds_np" + std::to_string(world_size());
  const auto dir = world_rank() == 0 ? scratch_dir("mpi_dem", folder)
                                     : std::filesystem::path(PSTAC_BINARY_DIR) / "test_output" /
                                           "mpi_dem" / folder;
  MPI_Barrier(MPI_COMM_WORLD);
  const auto path = dir / "bonded.h5";
  Bonded ref = build(MPI_COMM_SELF);
  for (int k = 0; k < before; ++k) ref.solver->step();
  MPI_Comm writer;
  MPI_Comm_split(MPI_COMM_WORLD, world_rank() == 0 ? 0 : MPI_UNDEFINED, 0, &writer);
  if (world_rank() == 0) {
    Bonded w = build(writer);
    for (int k = 0; k < before; ++k) w.solver->step();
    io::write_checkpoint(*w.solver, path);
    // Writing takes every particle's bonds and puts them back: the run goes on unchanged.
    for (int k = 0; k < 10; ++k) w.solver->step();
    Bonded twin = build(MPI_COMM_SELF);
    for (int k = 0; k < before + 10; ++k) twin.solver->step();
    CHECK(compare(*w.solver, *twin.solver).differ == 0);
    MPI_Comm_free(&writer);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  Bonded par = make_solver(MPI_COMM_WORLD);
  io::read_checkpoint(*par.solver, path);
  ref.bonds->reduce(MPI_COMM_SELF);
  par.bonds->reduce(MPI_COMM_WORLD);
  CHECK(par.bonds->counts().intact == ref.bonds->counts().intact);
  const BondCounts a = step_alike(ref, par, after);
  CHECK(a.broken_tension + a.broken_shear > 0);
  const Comparison cmp = compare(*par.solver, *ref.solver);
  CHECK(summed(*par.solver, cmp.missing) == 0);
  const long differ = summed(*par.solver, cmp.differ);
  if (world_rank() == 0)
    std::printf("bonds restarted on %d ranks: %ld intact, %ld broken in tension, %ld in shear "
                "(as the reference); max |dx|/L %.3g, %ld grains differ in bits\n",
                world_size(), a.intact, a.broken_tension, a.broken_shear, cmp.max_dx, differ);
  // As the other checkpoint test: a restart adds a rebuild; round-off is what is promised.
  CHECK(cmp.max_dx <= 1e-9);
}
