// Blocks: sizes against the cut-off, the cap on their number, and neighbours with periodic
// images (each block's 26-neighbourhood as distinct (block, image) pairs).
#include "parallel/block_grid.hpp"
#include "pstac_catch.hpp"

#include <algorithm>
#include <set>

using namespace pstac;
using namespace pstac::parallel;

namespace {
dem::Domain box(const Vec3& hi, bool px, bool py, bool pz) {
  dem::Domain d;
  d.lo = {0, 0, 0};
  d.hi = hi;
  d.periodic[0] = px;
  d.periodic[1] = py;
  d.periodic[2] = pz;
  return d;
}
} // namespace

TEST_CASE("blocks are at least a cut-off wide and capped in number", "[parallel][blocks]") {
  BlockGrid g;
  g.setup(box({0.1, 0.05, 0.02}, false, false, false), 0.011);
  CHECK(g.dims(0) == 9);
  CHECK(g.dims(1) == 4);
  CHECK(g.dims(2) == 1);
  CHECK(g.min_width() >= 0.011);
  g.setup(box({1, 1, 1}, false, false, false), 0.001, 4096);
  CHECK(g.count() <= 4096);
  CHECK(g.count() > 1000); // widened, not collapsed
  CHECK(g.min_width() >= 0.001);
  // Points map to the block that holds them; outside points clamp to the edge blocks.
  g.setup(box({0.1, 0.1, 0.1}, false, false, false), 0.025);
  CHECK(g.block_of({0.001, 0.001, 0.001}) == 0);
  CHECK(g.block_of({0.099, 0.099, 0.099}) == g.count() - 1);
  CHECK(g.block_of({-1, -1, -1}) == 0);
  const auto c = g.coords(g.block_of({0.03, 0.06, 0.09}));
  CHECK(c == std::array<int, 3>{1, 2, 3});
}

TEST_CASE("block neighbours: interior, open edges and periodic images", "[parallel][blocks]") {
  BlockGrid g;
  g.setup(box({0.4, 0.4, 0.4}, false, false, false), 0.1); // 4 x 4 x 4
  REQUIRE(g.count() == 64);
  const int inner = 1 + 4 * (1 + 4 * 1), corner = 0;
  CHECK(g.neighbors(inner).size() == 26u);
  CHECK(g.neighbors(corner).size() == 7u);
  for (const auto& n : g.neighbors(inner)) CHECK(n.image == std::array<int, 3>{0, 0, 0});

  g.setup(box({0.4, 0.4, 0.4}, true, true, true), 0.1);
  for (int b = 0; b < g.count(); ++b) CHECK(g.neighbors(b).size() == 26u);
  // Block 0's neighbour at -x is block 3 seen one box length down: image -1 along x.
  bool found = false;
  for (const auto& n : g.neighbors(0))
    if (n.block == 3 && n.image == std::array<int, 3>{-1, 0, 0}) found = true;
  CHECK(found);

  // A periodic axis one block long: the block is its own neighbour under images +-1.
  g.setup(box({0.15, 0.4, 0.4}, true, false, false), 0.1);
  REQUIRE(g.dims(0) == 1);
  std::set<std::array<int, 3>> self_images;
  for (const auto& n : g.neighbors(0))
    if (n.block == 0) self_images.insert(n.image);
  CHECK(self_images == std::set<std::array<int, 3>>{{-1, 0, 0}, {1, 0, 0}});
  // Never b itself under image 0, never a pair twice.
  for (int b = 0; b < g.count(); ++b) {
    const auto& ns = g.neighbors(b);
    for (std::size_t i = 0; i < ns.size(); ++i) {
      CHECK_FALSE((ns[i].block == b && ns[i].image == std::array<int, 3>{0, 0, 0}));
      for (std::size_t j = i + 1; j < ns.size(); ++j)
        CHECK_FALSE((ns[i].block == ns[j].block && ns[i].image == ns[j].image));
    }
  }
}
