// Partitioning blocks over ranks: every rank gets blocks, work is balanced, the result is
// deterministic, and the imbalance measure is max/mean.
#include "core/error.hpp"
#include "parallel/partition.hpp"
#include "pstac_catch.hpp"

#include <algorithm>
#include <numeric>
#include <set>

using namespace pstac;
using namespace pstac::parallel;

namespace {
BlockGrid grid(int nx, int ny, int nz) {
  dem::Domain d;
  d.lo = {0, 0, 0};
  d.hi = {0.1 * nx, 0.1 * ny, 0.1 * nz};
  BlockGrid g;
  g.setup(d, 0.1);
  return g;
}
} // namespace

TEST_CASE("imbalance is the busiest part over the mean", "[parallel][partition]") {
  const std::vector<double> work = {1, 1, 1, 3};
  CHECK(imbalance({0, 0, 1, 1}, work, 2) == Approx(4.0 / 3.0));
  CHECK(imbalance({0, 0, 0, 1}, work, 2) == Approx(1.0));
  CHECK(imbalance({0, 0, 0, 0}, work, 2) == Approx(2.0));
}

TEST_CASE("partitions balance uniform and skewed work", "[parallel][partition]") {
  const BlockGrid g = grid(12, 8, 4);
  const int nb = g.count();
  std::vector<double> uniform(nb, 1.0), skewed(nb, 0.01);
  // A pile in one corner: most of the work in a few blocks at low x.
  for (int b = 0; b < nb; ++b) {
    const auto c = g.coords(b);
    if (c[0] < 3) skewed[b] = 10.0 + c[1];
  }
  for (int parts : {2, 3, 4}) {
    for (const auto* work : {&uniform, &skewed}) {
      INFO(parts << " parts, " << (work == &uniform ? "uniform" : "skewed") << " work, "
                 << partition_method());
      const auto owner = partition_blocks(g, *work, parts);
      REQUIRE(owner.size() == static_cast<std::size_t>(nb));
      CHECK(std::set<int>(owner.begin(), owner.end()).size() == static_cast<std::size_t>(parts));
      CHECK(imbalance(owner, *work, parts) < 1.1);
      CHECK(owner == partition_blocks(g, *work, parts)); // deterministic
      const auto rcb = bisect_blocks(g, *work, parts);
      CHECK(imbalance(rcb, *work, parts) < 1.15);
    }
  }
  // A naive split by x-halves leaves the pile on one rank.
  std::vector<int> halves(nb);
  for (int b = 0; b < nb; ++b) halves[b] = g.coords(b)[0] < 6 ? 0 : 1;
  CHECK(imbalance(halves, skewed, 2) > 1.8);
}

TEST_CASE("more ranks than blocks is an input error", "[parallel][partition]") {
  const BlockGrid g = grid(2, 1, 1);
  CHECK_THROWS_AS(partition_blocks(g, {1.0, 1.0}, 3), InputError);
}
