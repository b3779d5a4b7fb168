// Particle size distributions: mono, truncated normal, log-normal and tabulated sieve data.
#pragma once

#include <random>
#include <string>
#include <vector>

namespace pstac::dem {

class SizeDistribution {
public:
  enum class Kind { Mono, Normal, LogNormal, Sieve };

  // All sizes are diameters in metres. Normal and log-normal are truncated to
  // [d_min, d_max] by rejection (thesis ch. 8: mean 175 um, 100-250 um).
  static SizeDistribution mono(double d);
  static SizeDistribution normal(double mean, double stddev, double d_min, double d_max);
  // Log-normal of the diameter with the given median and geometric standard deviation.
  static SizeDistribution lognormal(double median, double geo_std, double d_min, double d_max);
  // Sieve table: rows of (diameter, cumulative mass fraction passing, 0..1), ascending.
  // Sampling is by number, converted from mass fractions assuming equal density within
  // each class (the number weight of a class scales with 1/d^3 of its mean size).
  static SizeDistribution sieve(std::vector<double> diameters, std::vector<double> passing);
  // Reads a sieve CSV "diameter [m],passing [-]" (a unit in the header like [um] or [mm]
  // scales the first column); errors name file:line.
  static SizeDistribution sieve_file(const std::string& path);
  // The same on a table held in memory; `name` stands for the file in messages.
  static SizeDistribution sieve_text(const std::string& text, const std::string& name);

  double sample(std::mt19937_64& rng) const;
  double min_diameter() const { return d_min_; }
  double max_diameter() const { return d_max_; }
  Kind kind() const { return kind_; }

private:
  Kind kind_ = Kind::Mono;
  double a_ = 0.0, b_ = 0.0; // mono: d; normal: mean, std; lognormal: ln median, ln geo std
  double d_min_ = 0.0, d_max_ = 0.0;
  std::vector<double> edges_, cdf_; // sieve: class edges and cumulative number fraction
};

} // namespace pstac::dem
