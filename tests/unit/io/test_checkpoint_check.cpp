#include "dem/particle_record.hpp"
#include "io/checkpoint_check.hpp"
#include "pstac_catch.hpp"

#include <cmath>
#include <cstring>
#include <limits>

using namespace pstac;

namespace {

// Two particles in a 1 m box, one wall, one contributor; the first has one pair contact.
std::vector<double> two_records() {
  dem::ParticleStore p;
  p.resize(2);
  for (int i = 0; i < 2; ++i) {
    p.gid[i] = i;
    p.x[i] = {0.2 + 0.5 * i, 0.5, 0.5};
    p.radius[i] = 0.01;
    p.mass[i] = 1e-3;
    p.inertia[i] = 4e-8;
    p.material[i] = 0;
  }
  std::vector<double> out;
  const std::vector<dem::ContactHistory> wall(1);
  const std::vector<std::int64_t> partners = {1};
  const std::vector<dem::ContactHistory> row(1);
  dem::pack_migrant(p, 0, wall, partners, row, {{1.0, 2.0}}, out);
  dem::pack_migrant(p, 1, wall, {}, {}, {{}}, out);
  return out;
}

io::RecordLayout layout() {
  io::RecordLayout l;
  l.walls = 1;
  l.contributors = 1;
  l.materials = 1;
  l.domain.lo = {0, 0, 0};
  l.domain.hi = {1, 1, 1};
  l.particles = 2;
  return l;
}

// Offsets in the first record: state, one wall history, then the pair count.
constexpr std::size_t kPairCount = dem::kStateWords + dem::kHistoryWords;

} // namespace

TEST_CASE("sound checkpoint records pass", "[io][checkpoint]") {
  CHECK(io::check_records(two_records(), layout()).empty());
}

TEST_CASE("damaged checkpoint records are named, never trusted", "[io][checkpoint]") {
  auto r = two_records();
  SECTION("a pair count of 1e9") {
    r[kPairCount] = 1e9;
    CHECK_THAT(io::check_records(r, layout()), Catch::Contains("do not fit"));
  }
  SECTION("a negative or fractional pair count") {
    r[kPairCount] = -1;
    CHECK_FALSE(io::check_records(r, layout()).empty());
    r[kPairCount] = 0.5;
    CHECK_FALSE(io::check_records(r, layout()).empty());
  }
  SECTION("a NaN position") {
    r[2] = std::numeric_limits<double>::quiet_NaN();
    CHECK_THAT(io::check_records(r, layout()), Catch::Contains("not finite"));
  }
  SECTION("a negative radius") {
    r[16] = -0.01;
    CHECK_THAT(io::check_records(r, layout()), Catch::Contains("positive"));
  }
  SECTION("a material the configuration does not have") {
    r[19] = 3;
    CHECK_THAT(io::check_records(r, layout()), Catch::Contains("material"));
  }
  SECTION("flags or a partner id that no integer holds (found by fuzzing)") {
    r[20] = 1.15e164;
    CHECK_THAT(io::check_records(r, layout()), Catch::Contains("flags"));
    r = two_records();
    r[kPairCount + 1] = -5.2e33;
    CHECK_THAT(io::check_records(r, layout()), Catch::Contains("partner"));
  }
  SECTION("a particle far outside the domain") {
    r[1] = 5.0;
    CHECK_THAT(io::check_records(r, layout()), Catch::Contains("another set-up"));
  }
  SECTION("a records table cut short") {
    r.resize(r.size() - 3);
    CHECK_THAT(io::check_records(r, layout()), Catch::Contains("short"));
  }
  SECTION("a mesh state longer than the file") {
    r[kPairCount + 1 + 1 + dem::kHistoryWords] = 1e6;
    CHECK_THAT(io::check_records(r, layout()), Catch::Contains("does not fit"));
  }
  SECTION("fewer records than the header says") {
    auto l = layout();
    l.particles = 3;
    CHECK_THAT(io::check_records(r, l), Catch::Contains("header says 3"));
  }
}

TEST_CASE("the checkpoint digest changes with any flipped bit", "[io][checkpoint]") {
  const std::vector<double> head = {0.5, 100, 2, 0, 2, 1, 1, 0};
  const auto r = two_records();
  const std::uint64_t h = io::checkpoint_digest(head, r, {0, 0, 0}, {});
  for (std::size_t k = 0; k < r.size(); k += 7) {
    auto flipped = r;
    std::uint64_t bits;
    std::memcpy(&bits, &flipped[k], sizeof bits);
    bits ^= 1ULL << (k % 64);
    std::memcpy(&flipped[k], &bits, sizeof bits);
    CHECK(io::checkpoint_digest(head, flipped, {0, 0, 0}, {}) != h);
  }
  auto later = head;
  later[0] = 0.6;
  CHECK(io::checkpoint_digest(later, r, {0, 0, 0}, {}) != h);
  // The same words split differently between datasets are another file.
  CHECK(io::checkpoint_digest(head, r, {}, {{0, 0, 0}}) != h);
}
