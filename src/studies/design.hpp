// Designs of simulations: full factorial, Latin hypercube and Sobol expansions of factors
// (config keys with levels or ranges) into design points.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pstac::studies {

enum class DesignType { FullFactorial, LatinHypercube, Sobol };

struct DesignFactor {
  std::string name;                // [factor.NAME]
  std::string key;                 // the config key it sets, e.g. "contact.glass.glass.friction"
  std::vector<std::string> levels; // full factorial: the values as written (units allowed)
  std::vector<double> level_si;    // the same in SI, for the results table
  double lo = 0.0, hi = 0.0;       // Latin hypercube and Sobol: the range in SI
  bool log = false;                // sample the range evenly in log(value)
  bool integer = false;            // an integer key: sampled values are rounded
};

struct DesignPoint {
  std::vector<double> si;        // one value per factor, SI
  std::vector<std::string> text; // the override value per factor (a level as written, or SI)
};

// Unit-cube points of a Latin hypercube: `points` points in `dims` dimensions, each
// dimension cut into `points` equal strata with one point per stratum, at a uniform position
// inside it; the strata of the dimensions are paired by independent random permutations, all
// drawn from the raw output of a std::mt19937_64 seeded with `seed` (the same on every machine
// and standard library).
std::vector<std::vector<double>> latin_hypercube(std::size_t dims, long points, std::uint64_t seed);

// The first `points` points of the Sobol sequence in `dims` dimensions (Boost.Random's
// generator with its Joe-Kuo direction numbers), the origin first: the first 2^k points put one
// point in every 1/2^k of each dimension (without the origin they would not).
std::vector<std::vector<double>> sobol_points(std::size_t dims, long points);

// The design's points. Full factorial: every combination of the levels, the last factor
// varying fastest (`points` unused). Latin hypercube and Sobol: `points` points of the unit
// cube mapped onto each factor's range (in log for log factors, rounded for integer ones).
std::vector<DesignPoint> expand_design(DesignType type, const std::vector<DesignFactor>& factors,
                                       long points, std::uint64_t seed);

} // namespace pstac::studies
