#include "pstac_catch.hpp"
#include "studies/bracket_search.hpp"

#include <cmath>
#include <random>
#include <utility>

using namespace pstac::studies;

namespace {
// Angle-of-repose-like response: rises and saturates with friction, plus replicate noise.
double response(double mu) {
  return 40.0 * std::atan(3.0 * mu) / M_PI;
}
} // namespace

TEST_CASE("bracket search finds a noisy monotone root within tolerance", "[studies]") {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.4); // degrees, per replicate
  int calls = 0;
  auto eval = [&](double mu) {
    ++calls;
    std::vector<double> reps;
    for (int k = 0; k < 3; ++k) reps.push_back(response(mu) + noise(rng));
    return summarize(mu, reps);
  };
  SearchSettings s;
  s.lo = 0.05;
  s.hi = 1.5;
  s.target = 15.0;
  s.tolerance = 1.0;
  s.max_evaluations = 12;
  const SearchResult r = bracket_search(s, eval);
  REQUIRE(r.converged);
  CHECK(std::abs(r.best.mean - s.target) <= s.tolerance);
  CHECK(calls == static_cast<int>(r.history.size()));
  CHECK(r.history.size() <= 12);
  // The true root of the noise-free response is near 0.4; the noisy answer must be close.
  const double root = std::tan(15.0 * M_PI / 40.0) / 3.0;
  CHECK(std::abs(r.x - root) < 0.15);
  CHECK(r.history.front().x == s.lo);
  CHECK(r.history[1].x == s.hi);
}

TEST_CASE("bracket search converges from both sides on a saturating response", "[studies]") {
  // A steep rise that saturates (like the VE1 angle): plain regula falsi creeps in from the
  // saturated end one small step at a time; the Illinois rule halves the kept end's misfit.
  auto eval = [](double mu) { return summarize(mu, {30.0 * (1.0 - std::exp(-mu / 0.15))}); };
  SearchSettings s;
  s.lo = 0.05;
  s.hi = 1.5;
  s.target = 21.5;
  s.tolerance = 0.2;
  s.max_evaluations = 20;
  const SearchResult r = bracket_search(s, eval);
  REQUIRE(r.converged);
  CHECK(r.x == Approx(-0.15 * std::log(1.0 - 21.5 / 30.0)).margin(0.01));
  CHECK(r.history.size() <= 8);
}

TEST_CASE("coupled band search moves x inside the first target's band", "[studies]") {
  // Response 1 (VE1) rises steeply; response 2 (the VE2 ceiling) sits 0.5 below it. The first
  // stage accepted x = 0.515 (20.6, inside 21.5 +- 1) where response 2 is 20.1 (outside).
  auto r1 = [](double x) { return 40.0 * x; };
  int calls = 0;
  auto eval = [&](double x) {
    ++calls;
    return std::make_pair(summarize(x, {r1(x)}), summarize(x, {r1(x) - 0.5}));
  };
  const CoupledResult c =
      coupled_band_search(21.5, 21.5, 1.0, 0.005, 3, 0.515, summarize(0.515, {20.6}),
                          summarize(0.515, {20.1}), 0.5656, 22.63, eval);
  REQUIRE(c.converged);
  REQUIRE(c.steps.size() == 1);
  CHECK(calls == 1);
  // Both misfits equal: r1 = 21.75, r2 = 21.25.
  CHECK(c.steps[0].aim == Approx(21.75));
  CHECK(c.steps[0].r1.mean == Approx(21.75).margin(0.05));
  CHECK(c.steps[0].r2.mean == Approx(21.25).margin(0.05));
}

TEST_CASE("coupled band search gives up when the targets are incompatible", "[studies]") {
  // Response 2 is 2.5 below response 1: no x meets both within 1.
  auto eval = [](double x) {
    return std::make_pair(summarize(x, {40.0 * x}), summarize(x, {40.0 * x - 2.5}));
  };
  const CoupledResult c =
      coupled_band_search(21.5, 21.5, 1.0, 0.005, 3, 0.515, summarize(0.515, {20.6}),
                          summarize(0.515, {18.1}), 0.5656, 22.63, eval);
  CHECK_FALSE(c.converged);
  CHECK(c.steps.size() <= 3);
  for (const CoupledStep& k : c.steps) CHECK(k.r1.mean <= 22.63);
}

TEST_CASE("bracket search works for a falling response too", "[studies]") {
  auto eval = [](double x) { return summarize(x, {10.0 - 4.0 * x}); };
  SearchSettings s;
  s.lo = 0.0;
  s.hi = 2.0;
  s.target = 3.0;
  s.tolerance = 0.01;
  s.max_evaluations = 10;
  const SearchResult r = bracket_search(s, eval);
  REQUIRE(r.converged);
  CHECK(r.x == Approx(1.75).margin(0.01));
}

TEST_CASE("bracket search refuses a target outside its bracket", "[studies]") {
  auto eval = [](double x) { return summarize(x, {x}); };
  SearchSettings s;
  s.lo = 0.0;
  s.hi = 1.0;
  s.target = 2.0;
  s.tolerance = 0.1;
  const SearchResult r = bracket_search(s, eval);
  CHECK_FALSE(r.converged);
  CHECK(r.history.size() == 2);
  CHECK(r.message.find("not bracketed") != std::string::npos);
}

TEST_CASE("bracket search stops at its evaluation budget", "[studies]") {
  // A step response: no x gives a value within tolerance of the target.
  auto eval = [](double x) { return summarize(x, {x < 0.5 ? 0.0 : 10.0}); };
  SearchSettings s;
  s.lo = 0.0;
  s.hi = 1.0;
  s.target = 5.0;
  s.tolerance = 0.5;
  s.max_evaluations = 6;
  const SearchResult r = bracket_search(s, eval);
  CHECK_FALSE(r.converged);
  CHECK(r.history.size() == 6);
}

TEST_CASE("replicate summary gives mean and standard error", "[studies]") {
  const Evaluation e = summarize(0.3, {20.0, 22.0, 24.0});
  CHECK(e.mean == Approx(22.0));
  CHECK(e.stderr_mean == Approx(2.0 / std::sqrt(3.0)));
  CHECK(summarize(0.3, {5.0}).stderr_mean == 0.0);
}
