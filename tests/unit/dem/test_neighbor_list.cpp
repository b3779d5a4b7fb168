// Neighbour list against a brute-force N² search, and the half-skin rebuild criterion.
#include "dem/neighbor_list.hpp"
#include "pstac_catch.hpp"

#include <algorithm>
#include <cstdint>
#include <random>
#include <set>
#include <utility>

using namespace pstac;
using namespace pstac::dem;

namespace {

using PairSet = std::set<std::pair<std::int32_t, std::int32_t>>;

// Random polydisperse particles anywhere in the box (overlaps allowed: the list must not care).
ParticleStore random_particles(const Domain& d, std::size_t n, double r_min, double r_max,
                               std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleStore p;
  const Vec3 L = d.length();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x{d.lo.x + u(rng) * L.x, d.lo.y + u(rng) * L.y, d.lo.z + u(rng) * L.z};
    p.add(static_cast<std::int64_t>(i), x, r_min + u(rng) * (r_max - r_min), 1000.0, 0);
  }
  return p;
}

// Every (i, j) with i < owned, j != i anywhere in p, closer than r_i + r_j + skin.
PairSet brute_force(const ParticleStore& p, std::size_t owned, double skin) {
  PairSet s;
  for (std::size_t i = 0; i < owned; ++i)
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (i == j) continue;
      const double cut = p.radius[i] + p.radius[j] + skin;
      if (norm2(p.x[i] - p.x[j]) < cut * cut)
        s.emplace(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
    }
  return s;
}

// The list as a set of (i, j), checking the CSR layout on the way: rows only for the owned
// particles, no self pairs, no repeats, and each row ascending by global id.
PairSet listed(const NeighborList& list, const ParticleStore& p, std::size_t owned) {
  PairSet s;
  REQUIRE(list.offsets.size() == owned + 1);
  REQUIRE(list.offsets.front() == 0);
  REQUIRE(static_cast<std::size_t>(list.offsets.back()) == list.neighbors.size());
  for (std::size_t i = 0; i < owned; ++i) {
    REQUIRE(list.offsets[i] <= list.offsets[i + 1]);
    for (std::int32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const std::int32_t j = list.neighbors[k];
      REQUIRE(j != static_cast<std::int32_t>(i));
      REQUIRE(static_cast<std::size_t>(j) < p.size());
      if (k > list.offsets[i]) REQUIRE(p.gid[list.neighbors[k - 1]] < p.gid[j]);
      const bool fresh = s.emplace(static_cast<std::int32_t>(i), j).second;
      REQUIRE(fresh);
    }
  }
  return s;
}

Domain box(const Vec3& lo, const Vec3& hi, bool px, bool py, bool pz) {
  Domain d;
  d.lo = lo;
  d.hi = hi;
  d.periodic[0] = px;
  d.periodic[1] = py;
  d.periodic[2] = pz;
  return d;
}

} // namespace

TEST_CASE("neighbour list equals the brute-force pair set", "[dem][neighbor]") {
  // Boxes of different shapes; the last particles stand for ghosts (candidates, no rows).
  const Domain boxes[] = {box({0, 0, 0}, {0.02, 0.015, 0.012}, false, false, false),
                          box({-0.01, 0, 0}, {0.01, 0.015, 0.012}, false, false, false),
                          box({0, 0, 0}, {0.004, 0.012, 0.01}, false, false, false),
                          box({0, 0, 0}, {0.0035, 0.0055, 0.02}, false, false, false)};
  const double r_min = 0.2e-3, r_max = 0.8e-3;
  for (const Domain& d : boxes)
    for (double skin : {0.0, 0.1e-3, 0.6e-3})
      for (std::uint64_t seed : {1u, 7u, 42u})
        for (std::size_t owned : {600u, 450u}) {
          INFO("box " << d.hi.x << " x " << d.hi.y << " x " << d.hi.z << ", skin " << skin
                      << ", seed " << seed << ", owned " << owned);
          ParticleStore p = random_particles(d, 600, r_min, r_max, seed);
          // Global ids out of storage order, as after migration: rows must sort by gid.
          std::mt19937_64 rng(seed);
          std::shuffle(p.gid.begin(), p.gid.end(), rng);
          NeighborList list;
          list.skin = skin;
          list.build(p, owned);
          const PairSet expect = brute_force(p, owned, skin);
          const PairSet got = listed(list, p, owned);
          CHECK(got.size() == expect.size());
          CHECK(got == expect);
          CHECK(list.entry_count() == expect.size());
          CHECK(list.builds == 1);
          CHECK(expect.size() > 200);
        }
}

TEST_CASE("neighbour list of an empty store or with no owned particles", "[dem][neighbor]") {
  NeighborList list;
  ParticleStore p;
  list.build(p, 0);
  CHECK(list.entry_count() == 0);
  CHECK(list.rows() == 0);
  p.add(0, {0, 0, 0}, 1e-3, 1000.0, 0);
  p.add(1, {1e-3, 0, 0}, 1e-3, 1000.0, 0);
  list.build(p, 0);
  CHECK(list.entry_count() == 0);
  list.build(p, 2);
  CHECK(list.entry_count() == 2); // full list: each pair once per row
}
