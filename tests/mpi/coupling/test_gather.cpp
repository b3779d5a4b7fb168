// What particles see of the fluid (coupling::gather) and what face deposits give it: gather is
// deposit's transpose, reproduces linear fields between the centres (and on a face field's own
// axis up to the walls), and a face deposit conserves its amount. One rank, one patch.
#include "cfd/grid_loops.hpp"
#include "coupling/deposition.hpp"
#include "mpi/fluid_test_grid.hpp"
#include "pstac_catch.hpp"

#include <cmath>
#include <random>

using namespace pstac;
using namespace pstac::cfd;
using namespace pstac::coupling;

namespace {

// Position of stored element x of a field at `loc` (faces on the face axis, else centres).
double coord(const FluidGrid& g, Loc loc, int a, int i) {
  return face_axis(loc) == a ? g.face(a, i) : g.centre(a, i);
}

std::vector<PatchArray> linear_field(const FluidLayout& layout, Loc loc, const Vec3& slope) {
  const FluidGrid& g = layout.grid();
  std::vector<PatchArray> f{layout.make_array(0, loc)};
  for_stored(f[0], [&](const std::array<int, 3>& x) {
    double v = 1.0;
    for (int a = 0; a < g.dims(); ++a) v += comp(slope, a) * coord(g, loc, a, x[a]);
    f[0].at(x) = v;
  });
  return f;
}

} // namespace

TEST_CASE("gather is deposit's transpose and reproduces linear fields") {
  const FluidGrid g = make_test_grid(3, {false, true, false}, {10, 8, 6});
  const PatchPlan one = standalone_patches(g, 1, 1 << 20);
  const FluidLayout layout(g, one.cuts, one.owner, MPI_COMM_SELF);
  std::mt19937_64 rng(3);
  const Vec3 slope{0.7, -1.3, 2.1};
  for (const Loc loc : {Loc::Centre, Loc::FaceX, Loc::FaceY, Loc::FaceZ}) {
    const std::vector<PatchArray> lin = linear_field(layout, loc, slope);
    std::vector<PatchArray> noise{layout.make_array(0, loc)};
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (double& v : noise[0].values()) v = u01(rng);
    for (int n = 0; n < 200; ++n) {
      Vec3 x;
      for (int a = 0; a < 3; ++a) comp_ref(x, a) = g.lo(a) + u01(rng) * (g.hi(a) - g.lo(a));
      // Transpose: the weights deposit spreads are the weights gather reads.
      std::vector<PatchArray> spread{layout.make_array(0, loc)};
      deposit(layout, spread, x, 1.0, loc);
      double dot = 0.0, sum = 0.0;
      for (std::size_t j = 0; j < spread[0].values().size(); ++j) {
        dot += spread[0].values()[j] * noise[0].values()[j];
        sum += spread[0].values()[j];
      }
      REQUIRE(sum == Approx(1.0).epsilon(1e-14)); // conserved, at the walls too
      REQUIRE(gather(layout, noise, x, loc) == Approx(dot).epsilon(1e-13));
      // Linear fields come back exactly where the tent has both its elements inside: on the
      // face axis always, across it between the first and last centres (or periodic).
      bool interior = true;
      for (int a = 0; a < 3; ++a)
        if (face_axis(loc) != a && !g.periodic(a))
          interior =
              interior && comp(x, a) > g.centre(a, 0) && comp(x, a) < g.centre(a, g.cells(a) - 1);
      if (!interior) continue;
      double expect = 1.0;
      for (int a = 0; a < 3; ++a) expect += comp(slope, a) * comp(x, a);
      // Along periodic y the stored ghosts continue the coordinate (no wrap of the value).
      REQUIRE(gather(layout, lin, x, loc) == Approx(expect).epsilon(1e-12));
    }
  }
}
