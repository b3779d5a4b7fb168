// Direct forcing on 1, 2 and 4 ranks: the momentum it adds to the fluid is exactly the
// opposite of the load it reports on the body, and repeated passes drive the velocity at the
// markers to the body's.
#include "cfd/direct_forcing.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
using namespace pstac::cfd;

namespace {

struct Setup {
  FluidGrid grid;
  FluidLayout layout;
  FaceHalos halos;
  VelocityParts f;
  static std::array<AxisSpec, 3> axes() {
    std::array<AxisSpec, 3> a;
    for (int i = 0; i < 3; ++i) a[i].cells = i == 2 ? 1 : 32;
    return a;
  }
  static PatchPlan plan(const FluidGrid& g) {
    int n = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &n);
    return standalone_patches(g, n, 8);
  }
  Setup()
      : grid(axes(), 2, {true, true, false}, 2, "test"),
        layout(grid, plan(grid).cuts, plan(grid).owner, MPI_COMM_WORLD) {
    for (int c = 0; c < 2; ++c) {
      halos[c] = std::make_unique<FluidHalo>(layout, static_cast<Loc>(c));
      for (std::size_t k = 0; k < layout.local().size(); ++k) {
        f[c].push_back(layout.make_array(static_cast<int>(k), static_cast<Loc>(c)));
        PatchArray& a = f[c].back();
        std::array<int, 3> x{};
        for (x[1] = a.first(1); x[1] < a.last(1); ++x[1])
          for (x[0] = a.first(0); x[0] < a.last(0); ++x[0]) {
            const int i = (x[0] + 32) % 32, j = (x[1] + 32) % 32;
            a.at(x) = 0.2 * std::sin(0.3 * i + c) + 0.1 * std::cos(0.2 * j);
          }
      }
      halos[c]->exchange(f[c]);
    }
  }
  // Sum over owned faces of F times the face's volume (momentum per density).
  Vec3 momentum() const {
    double m[2] = {0.0, 0.0};
    for (int c = 0; c < 2; ++c)
      for (std::size_t k = 0; k < layout.local().size(); ++k) {
        const Patch& p = layout.local_patch(static_cast<int>(k));
        for (int j = p.lo[1]; j < p.lo[1] + p.n[1]; ++j)
          for (int i = p.lo[0]; i < p.lo[0] + p.n[0]; ++i)
            m[c] += f[c][k](i, j, 0) * grid.width(0, i) * grid.width(1, j) * grid.width(2, 0);
      }
    MPI_Allreduce(MPI_IN_PLACE, m, 2, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return {m[0], m[1], 0.0};
  }
};

} // namespace

TEST_CASE("direct forcing adds to the fluid what it takes from the body") {
  Setup s;
  const double h = 1.0 / 32;
  ImmersedBody body = cylinder_body("c", {0.43, 0.52, 0.5}, 0.2, 1.0, 1, h, h);
  body.velocity = {0.3, -0.1, 0.0};
  const double dt = 0.01;
  const Vec3 before = s.momentum();
  const auto loads = DirectForcing(s.layout, 1).apply({body}, s.halos, dt, s.f);
  const Vec3 added = s.momentum() - before;
  INFO("added " << added.x << ", " << added.y << " load " << loads[0].force.x << ", "
                << loads[0].force.y);
  REQUIRE(std::fabs(added.x) > 1e-4);
  REQUIRE(added.x == Approx(-loads[0].force.x * dt).epsilon(1e-10));
  REQUIRE(added.y == Approx(-loads[0].force.y * dt).epsilon(1e-10));
}

TEST_CASE("more forcing passes bring the marker velocity closer to the body's") {
  const double h = 1.0 / 32;
  double slip[2];
  for (int n : {1, 8}) {
    Setup s;
    ImmersedBody body = cylinder_body("c", {0.5, 0.5, 0.5}, 0.2, 1.0, 1, h, h);
    body.velocity = {0.3, -0.1, 0.0};
    DirectForcing forcing(s.layout, n);
    forcing.apply({body}, s.halos, 0.01, s.f);
    // The remaining slip: the force one more pass would apply, times dt.
    const auto next = DirectForcing(s.layout, 1).apply({body}, s.halos, 0.01, s.f);
    slip[n == 1 ? 0 : 1] = std::hypot(next[0].force.x, next[0].force.y);
  }
  INFO("slip force after 1 pass " << slip[0] << ", after 8 " << slip[1]);
  REQUIRE(slip[1] < 0.5 * slip[0]);
}
