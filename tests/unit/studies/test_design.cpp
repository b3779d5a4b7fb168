#include "pstac_catch.hpp"
#include "studies/design.hpp"

#include <algorithm>
#include <cmath>
#include <set>

using namespace pstac::studies;

TEST_CASE("full factorial design: every combination, the last factor fastest",
          "[studies][design]") {
  DesignFactor a{"a", "x.a", {"1", "2"}, {1.0, 2.0}};
  DesignFactor b{"b", "x.b", {"10mm", "20mm", "30mm"}, {0.01, 0.02, 0.03}};
  const auto p = expand_design(DesignType::FullFactorial, {a, b}, 0, 1);
  REQUIRE(p.size() == 6);
  CHECK(p[0].text == std::vector<std::string>{"1", "10mm"});
  CHECK(p[1].text == std::vector<std::string>{"1", "20mm"});
  CHECK(p[3].text == std::vector<std::string>{"2", "10mm"});
  CHECK(p[5].si == std::vector<double>{2.0, 0.03});
}

TEST_CASE("Latin hypercube: one point per stratum in every dimension, reproducible",
          "[studies][design]") {
  const long n = 37;
  const auto u = latin_hypercube(3, n, 11);
  REQUIRE(u.size() == static_cast<std::size_t>(n));
  for (std::size_t d = 0; d < 3; ++d) {
    std::set<long> strata;
    for (const auto& p : u) {
      CHECK(p[d] >= 0.0);
      CHECK(p[d] < 1.0);
      strata.insert(static_cast<long>(std::floor(p[d] * n)));
    }
    CHECK(strata.size() == static_cast<std::size_t>(n));
  }
  CHECK(latin_hypercube(3, n, 11) == u);
  CHECK(latin_hypercube(3, n, 12) != u);
  // The dimensions are paired by independent permutations, not all alike.
  bool differ = false;
  for (const auto& p : u) differ = differ || std::floor(p[0] * n) != std::floor(p[1] * n);
  CHECK(differ);
}

TEST_CASE("Sobol points: the first 2^k fill every 1/2^k stratum of each dimension once",
          "[studies][design]") {
  for (std::size_t dims : {1u, 2u, 5u}) {
    const auto u = sobol_points(dims, 64);
    REQUIRE(u.size() == 64);
    CHECK(u[0] == std::vector<double>(dims, 0.0)); // the origin, then the centre
    CHECK(u[1] == std::vector<double>(dims, 0.5));
    for (std::size_t d = 0; d < dims; ++d)
      for (int k : {1, 2, 3, 4, 5, 6}) {
        const long m = 1L << k;
        std::set<long> strata;
        for (long i = 0; i < m; ++i) strata.insert(static_cast<long>(std::floor(u[i][d] * m)));
        CHECK(strata.size() == static_cast<std::size_t>(m));
      }
  }
  // Two dimensions: the first 16 points fill every cell of a 4 x 4 grid once.
  const auto u = sobol_points(2, 16);
  std::set<std::pair<int, int>> cells;
  for (const auto& p : u) cells.insert({int(p[0] * 4), int(p[1] * 4)});
  CHECK(cells.size() == 16);
}

TEST_CASE("design ranges: linear, log and integer scaling", "[studies][design]") {
  DesignFactor lin;
  lin.lo = 0.04;
  lin.hi = 0.1;
  DesignFactor lg;
  lg.lo = 1e-3;
  lg.hi = 1e-1;
  lg.log = true;
  DesignFactor in;
  in.lo = 1;
  in.hi = 5;
  in.integer = true;
  const auto p = expand_design(DesignType::Sobol, {lin, lg, in}, 4, 1);
  REQUIRE(p.size() == 4);
  // The first Sobol point is the origin (the low ends), the second the centre: the middle of
  // the range, the geometric middle in log.
  CHECK(p[0].si[0] == 0.04);
  CHECK(p[0].si[1] == Approx(1e-3));
  CHECK(p[1].si[0] == Approx(0.07));
  CHECK(p[1].si[1] == Approx(1e-2));
  CHECK(p[1].si[2] == 3.0);
  CHECK(p[1].text[2] == "3");
  for (const auto& q : p) {
    CHECK(q.si[0] >= 0.04);
    CHECK(q.si[0] < 0.1);
    CHECK(q.si[2] == std::round(q.si[2]));
  }
}
