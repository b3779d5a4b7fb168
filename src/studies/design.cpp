#include "studies/design.hpp"

#include <algorithm>
#include <boost/random/sobol.hpp>
#include <cmath>
#include <fmt/format.h>
#include <numeric>
#include <random>

namespace pstac::studies {

std::vector<std::vector<double>> latin_hypercube(std::size_t dims, long points,
                                                 std::uint64_t seed) {
  std::vector<std::vector<double>> u(static_cast<std::size_t>(std::max(0L, points)),
                                     std::vector<double>(dims));
  std::mt19937_64 rng(seed);
  // Uniform in [0, 1) from the top 53 bits: std::uniform_real_distribution's algorithm is not
  // fixed by the standard either.
  auto jitter = [&rng] { return static_cast<double>(rng() >> 11) * std::ldexp(1.0, -53); };
  std::vector<long> strata(u.size());
  for (std::size_t d = 0; d < dims; ++d) {
    std::iota(strata.begin(), strata.end(), 0L);
    // Fisher-Yates with the engine's raw output: std::shuffle's use of the engine is not
    // specified, so its permutation could differ between standard libraries.
    for (std::size_t i = strata.size(); i > 1; --i) std::swap(strata[i - 1], strata[rng() % i]);
    for (std::size_t i = 0; i < u.size(); ++i)
      u[i][d] = (static_cast<double>(strata[i]) + jitter()) / static_cast<double>(points);
  }
  return u;
}

std::vector<std::vector<double>> sobol_points(std::size_t dims, long points) {
  std::vector<std::vector<double>> u;
  if (dims == 0 || points <= 0) return u;
  // Boost's engine starts at the sequence's second point (the centre); the origin comes first,
  // so that the first 2^k points are a net that puts one point in every 1/2^k of each range.
  boost::random::sobol gen(dims);
  const double scale = std::ldexp(1.0, -64); // the engine gives 64-bit integers
  u.resize(static_cast<std::size_t>(points), std::vector<double>(dims, 0.0));
  for (std::size_t i = 1; i < u.size(); ++i)
    for (double& x : u[i]) x = static_cast<double>(gen()) * scale;
  return u;
}

namespace {

// One factor's value at unit coordinate t in [0, 1): linear or log interpolation, rounded
// to the nearest integer (within the range) for integer keys.
double scaled(const DesignFactor& f, double t) {
  double v = f.log ? std::exp(std::log(f.lo) + t * (std::log(f.hi) - std::log(f.lo)))
                   : f.lo + t * (f.hi - f.lo);
  if (f.integer) v = std::clamp(std::round(v), std::ceil(f.lo), std::floor(f.hi));
  return v;
}

} // namespace

std::vector<DesignPoint> expand_design(DesignType type, const std::vector<DesignFactor>& factors,
                                       long points, std::uint64_t seed) {
  std::vector<DesignPoint> out;
  if (factors.empty()) return out;
  if (type == DesignType::FullFactorial) {
    std::size_t total = 1;
    for (const auto& f : factors) total *= f.levels.size();
    for (std::size_t n = 0; n < total; ++n) {
      DesignPoint p;
      p.si.resize(factors.size());
      p.text.resize(factors.size());
      std::size_t rest = n;
      for (std::size_t k = factors.size(); k-- > 0;) {
        const std::size_t i = rest % factors[k].levels.size();
        rest /= factors[k].levels.size();
        p.si[k] = factors[k].level_si[i];
        p.text[k] = factors[k].levels[i];
      }
      out.push_back(std::move(p));
    }
    return out;
  }
  const auto u = type == DesignType::Sobol ? sobol_points(factors.size(), points)
                                           : latin_hypercube(factors.size(), points, seed);
  for (const auto& row : u) {
    DesignPoint p;
    for (std::size_t k = 0; k < factors.size(); ++k) {
      const double v = scaled(factors[k], row[k]);
      p.si.push_back(v);
      p.text.push_back(factors[k].integer ? fmt::format("{:.0f}", v) : fmt::format("{:.17g}", v));
    }
    out.push_back(std::move(p));
  }
  return out;
}

} // namespace pstac::studies
