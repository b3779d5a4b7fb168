// Graded axes: uniform spacing, geometric ratios, tanh clustering and symmetry, the ghost
// widths of the fluid grid (mirrored at walls, wrapped across periodic axes), bad specs.
#include "cfd/fluid_grid.hpp"
#include "core/error.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
using namespace pstac::cfd;

namespace {
AxisSpec spec(int n, Grading g, double stretch, Cluster c) {
  AxisSpec s;
  s.lo = -1.0;
  s.hi = 2.0;
  s.cells = n;
  s.grading = g;
  s.stretch = stretch;
  s.cluster = c;
  return s;
}
} // namespace

TEST_CASE("a uniform axis has equal cells from lo to hi") {
  const auto f = face_coordinates(spec(10, Grading::Uniform, 1.0, Cluster::Both), "test");
  REQUIRE(f.size() == 11);
  REQUIRE(f.front() == -1.0);
  REQUIRE(f.back() == 2.0);
  for (int i = 0; i < 10; ++i) REQUIRE(f[i + 1] - f[i] == Approx(0.3).epsilon(1e-12));
}

TEST_CASE("a geometric axis grows by the ratio from its clustered end") {
  const auto low = face_coordinates(spec(12, Grading::Geometric, 1.1, Cluster::Low), "test");
  for (int i = 0; i + 2 < 13; ++i)
    REQUIRE((low[i + 2] - low[i + 1]) / (low[i + 1] - low[i]) == Approx(1.1).epsilon(1e-10));
  const auto high = face_coordinates(spec(12, Grading::Geometric, 1.1, Cluster::High), "test");
  REQUIRE(high[12] - high[11] == Approx(low[1] - low[0]).epsilon(1e-12));
  const auto both = face_coordinates(spec(12, Grading::Geometric, 1.2, Cluster::Both), "test");
  for (int i = 0; i < 6; ++i) {
    REQUIRE(both[i + 1] - both[i] == Approx(both[12 - i] - both[11 - i]).epsilon(1e-12));
    if (i < 5)
      REQUIRE((both[i + 2] - both[i + 1]) / (both[i + 1] - both[i]) == Approx(1.2).epsilon(1e-10));
  }
  REQUIRE(both[6] == Approx(0.5).epsilon(1e-12)); // the middle face at the middle
}

TEST_CASE("a tanh axis clusters at the requested end and is symmetric when both") {
  const auto f = face_coordinates(spec(20, Grading::Tanh, 2.0, Cluster::Both), "test");
  for (int i = 0; i < 10; ++i) {
    REQUIRE(f[i + 1] - f[i] == Approx(f[20 - i] - f[19 - i]).epsilon(1e-10));
    REQUIRE(f[i + 1] - f[i] < f[i + 2] - f[i + 1] + 1e-15); // growing towards the middle
  }
  const auto low = face_coordinates(spec(20, Grading::Tanh, 2.0, Cluster::Low), "test");
  for (int i = 0; i + 1 < 20; ++i) REQUIRE(low[i + 1] - low[i] < low[i + 2] - low[i + 1]);
}

TEST_CASE("bad gradings are input errors") {
  REQUIRE_THROWS_AS(face_coordinates(spec(11, Grading::Geometric, 1.1, Cluster::Both), "t"),
                    InputError);
  REQUIRE_THROWS_AS(face_coordinates(spec(10, Grading::Tanh, 0.0, Cluster::Low), "t"), InputError);
  REQUIRE_THROWS_AS(face_coordinates(spec(0, Grading::Uniform, 1.0, Cluster::Low), "t"),
                    InputError);
}

TEST_CASE("the grid's ghost faces mirror walls and wrap periodic axes") {
  std::array<AxisSpec, 3> axes{spec(8, Grading::Geometric, 1.3, Cluster::Low),
                               spec(8, Grading::Geometric, 1.3, Cluster::Low),
                               spec(1, Grading::Uniform, 1.0, Cluster::Both)};
  const FluidGrid g(axes, 2, {false, true, false}, 2, "test");
  REQUIRE(g.ghost(2) == 0);
  REQUIRE(g.cells(2) == 1);
  for (int m = 1; m <= 2; ++m) {
    // x: a wall on both sides, widths mirrored.
    REQUIRE(g.width(0, -m) == Approx(g.width(0, m - 1)).epsilon(1e-12));
    REQUIRE(g.width(0, 7 + m) == Approx(g.width(0, 8 - m)).epsilon(1e-12));
    // y: periodic, the widths of the other end.
    REQUIRE(g.width(1, -m) == Approx(g.width(1, 8 - m)).epsilon(1e-12));
    REQUIRE(g.width(1, 7 + m) == Approx(g.width(1, m - 1)).epsilon(1e-12));
  }
  REQUIRE(g.centre_gap(0, 0) == Approx(g.width(0, 0)).epsilon(1e-12)); // to the mirrored ghost
}

TEST_CASE("a core axis is uniform in its core and grows by at most the ratio outside") {
  AxisSpec s = spec(20, Grading::Core, 1.1, Cluster::Both);
  s.core_lo = 0.0;
  s.core_hi = 0.5;
  const auto f = face_coordinates(s, "test");
  REQUIRE(f.front() == -1.0);
  REQUIRE(f.back() == 2.0);
  const double h = 0.025;
  int core = 0;
  for (std::size_t i = 0; i + 1 < f.size(); ++i) {
    const double w = f[i + 1] - f[i];
    if (f[i] >= -1e-12 && f[i + 1] <= 0.5 + 1e-12) {
      REQUIRE(w == Approx(h).epsilon(1e-9));
      ++core;
    }
    if (i + 2 < f.size()) {
      const double next = f[i + 2] - f[i + 1];
      REQUIRE(std::max(next / w, w / next) <= 1.1 + 1e-9);
    }
  }
  REQUIRE(core == 20);
  s.core_hi = 2.5;
  REQUIRE_THROWS_AS(face_coordinates(s, "t"), InputError);
}
