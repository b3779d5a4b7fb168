// Size distributions: sample statistics against the analytic truncated distributions.
#include "core/error.hpp"
#include "dem/size_distribution.hpp"
#include "pstac_catch.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

using namespace pstac;
using namespace pstac::dem;
namespace fs = std::filesystem;

namespace {

double phi(double z) {
  return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi);
}
double Phi(double z) {
  return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

// Mean and variance of a normal (mu, sigma) truncated to [lo, hi].
struct Moments {
  double mean, var;
};
Moments truncated_normal(double mu, double sigma, double lo, double hi) {
  const double a = (lo - mu) / sigma, b = (hi - mu) / sigma;
  const double z = Phi(b) - Phi(a);
  const double m1 = (phi(a) - phi(b)) / z;
  return {mu + sigma * m1, sigma * sigma * (1.0 + (a * phi(a) - b * phi(b)) / z - m1 * m1)};
}

std::vector<double> draw(const SizeDistribution& s, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> d(n);
  for (double& x : d) x = s.sample(rng);
  return d;
}

Moments sample_moments(const std::vector<double>& d) {
  double m = 0.0;
  for (double x : d) m += x;
  m /= d.size();
  double v = 0.0;
  for (double x : d) v += (x - m) * (x - m);
  return {m, v / (d.size() - 1)};
}

// A file in the temp directory, removed at scope exit.
struct TempFile {
  fs::path path;
  TempFile(const std::string& name, const std::string& text)
      : path(fs::temp_directory_path() /
             ("pstac_sieve_" + std::to_string(::getpid()) + "_" + name)) {
    std::ofstream(path) << text;
  }
  ~TempFile() {
    std::error_code ec;
    fs::remove(path, ec);
  }
};

// Number fraction per class of a sieve table (mass fraction / mean diameter³, normalised).
std::vector<double> number_fractions(const std::vector<double>& d, const std::vector<double>& p) {
  std::vector<double> w;
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < d.size(); ++k) {
    const double dm = 0.5 * (d[k] + d[k + 1]);
    w.push_back((p[k + 1] - p[k]) / (dm * dm * dm));
    total += w.back();
  }
  for (double& x : w) x /= total;
  return w;
}

// Checks the class counts of samples against the expected number fractions, within 5 binomial
// standard deviations, and that every sample lies inside the table.
void check_sieve_counts(const std::vector<double>& samples, const std::vector<double>& edges,
                        const std::vector<double>& frac) {
  std::vector<long> count(frac.size(), 0);
  for (double x : samples) {
    REQUIRE(x >= edges.front());
    REQUIRE(x <= edges.back());
    std::size_t k = 0;
    while (k + 1 < frac.size() && x >= edges[k + 1]) ++k;
    ++count[k];
  }
  const double n = static_cast<double>(samples.size());
  for (std::size_t k = 0; k < frac.size(); ++k) {
    INFO("class " << k << ": " << count[k] << " of " << n << ", expected fraction " << frac[k]);
    const double sd = std::sqrt(n * frac[k] * (1.0 - frac[k]));
    CHECK(std::abs(count[k] - n * frac[k]) <= 5.0 * sd + 1.0);
  }
}

} // namespace

TEST_CASE("mono size distribution gives one diameter", "[dem][sizes]") {
  const SizeDistribution s = SizeDistribution::mono(175e-6);
  CHECK(s.kind() == SizeDistribution::Kind::Mono);
  CHECK(s.min_diameter() == 175e-6);
  CHECK(s.max_diameter() == 175e-6);
  for (double d : draw(s, 100, 3)) CHECK(d == 175e-6);
}

TEST_CASE("truncated normal: thesis distribution 175 um, 100-250 um", "[dem][sizes]") {
  struct Case {
    double mu, sigma, lo, hi;
  };
  // The thesis case (symmetric: mean stays 175 um) and two asymmetric truncations whose
  // mean and spread differ from mu and sigma, so the test sees the truncation.
  for (const Case c : {Case{175e-6, 30e-6, 100e-6, 250e-6}, Case{150e-6, 40e-6, 100e-6, 250e-6},
                       Case{120e-6, 60e-6, 100e-6, 250e-6}}) {
    INFO("mu " << c.mu << " sigma " << c.sigma);
    const SizeDistribution s = SizeDistribution::normal(c.mu, c.sigma, c.lo, c.hi);
    CHECK(s.min_diameter() == c.lo);
    CHECK(s.max_diameter() == c.hi);
    const std::size_t n = 200000;
    const auto d = draw(s, n, 17);
    CHECK(*std::min_element(d.begin(), d.end()) >= c.lo);
    CHECK(*std::max_element(d.begin(), d.end()) <= c.hi);
    const Moments want = truncated_normal(c.mu, c.sigma, c.lo, c.hi);
    const Moments got = sample_moments(d);
    const double se = std::sqrt(want.var / n);
    CHECK(std::abs(got.mean - want.mean) < 5.0 * se);
    CHECK(got.var == Approx(want.var).epsilon(0.02));
  }
  // The asymmetric truncation shifts the mean well beyond the sampling error.
  const Moments shifted = truncated_normal(120e-6, 60e-6, 100e-6, 250e-6);
  CHECK(shifted.mean > 145e-6);
}

TEST_CASE("log-normal: sample median and geometric spread", "[dem][sizes]") {
  const double median = 175e-6, gsd = 1.25;
  // Truncation symmetric in log space keeps the median and the mean of ln d.
  const double lo = median / std::pow(gsd, 2.5), hi = median * std::pow(gsd, 2.5);
  const SizeDistribution s = SizeDistribution::lognormal(median, gsd, lo, hi);
  const std::size_t n = 200001;
  auto d = draw(s, n, 23);
  CHECK(*std::min_element(d.begin(), d.end()) >= lo);
  CHECK(*std::max_element(d.begin(), d.end()) <= hi);
  std::vector<double> logs(n);
  for (std::size_t i = 0; i < n; ++i) logs[i] = std::log(d[i]);
  const Moments want =
      truncated_normal(std::log(median), std::log(gsd), std::log(lo), std::log(hi));
  const Moments got = sample_moments(logs);
  CHECK(std::abs(got.mean - std::log(median)) < 5.0 * std::sqrt(want.var / n));
  CHECK(got.var == Approx(want.var).epsilon(0.02));
  std::nth_element(d.begin(), d.begin() + n / 2, d.end());
  // The median's standard error is about sqrt(pi/2) sigma/sqrt(n) in ln d.
  CHECK(std::abs(std::log(d[n / 2] / median)) < 5.0 * 1.26 * std::log(gsd) / std::sqrt(n));

  // An asymmetric truncation moves the median, so the check above can fail.
  const SizeDistribution cut = SizeDistribution::lognormal(median, gsd, median, hi);
  auto e = draw(cut, 10001, 23);
  std::nth_element(e.begin(), e.begin() + 5000, e.end());
  CHECK(e[5000] > 1.05 * median);
}

TEST_CASE("sieve table: class counts follow the number fractions", "[dem][sizes]") {
  const std::vector<double> d{100e-6, 150e-6, 200e-6, 250e-6};
  const std::vector<double> p{0.0, 0.2, 0.7, 1.0};
  const SizeDistribution s = SizeDistribution::sieve(d, p);
  CHECK(s.kind() == SizeDistribution::Kind::Sieve);
  CHECK(s.min_diameter() == 100e-6);
  CHECK(s.max_diameter() == 250e-6);
  const auto frac = number_fractions(d, p);
  // By number the small class dominates although it holds only 20 % of the mass.
  CHECK(frac[0] > 0.4);
  check_sieve_counts(draw(s, 100000, 5), d, frac);
}

TEST_CASE("sieve table read from a CSV file", "[dem][sizes]") {
  const std::vector<double> d{80e-6, 120e-6, 180e-6, 250e-6, 300e-6};
  const std::vector<double> p{0.0, 0.1, 0.45, 0.9, 1.0};
  const auto frac = number_fractions(d, p);

  SECTION("micrometres in the header") {
    TempFile f("um.csv", "diameter [um],passing [-]\n"
                         "# a comment\n"
                         "80,0\n120,0.1\n180,0.45\n\n250,0.9\n300,1.0\n");
    const SizeDistribution s = SizeDistribution::sieve_file(f.path.string());
    CHECK(s.min_diameter() == Approx(80e-6).epsilon(1e-12));
    CHECK(s.max_diameter() == Approx(300e-6).epsilon(1e-12));
    check_sieve_counts(draw(s, 100000, 9), d, frac);
  }
  SECTION("metres in exponent notation (the first row must not be taken for a header)") {
    TempFile f("m.csv", "diameter [m];passing [-]\n"
                        "8e-5;0\n1.2e-4;0.1\n1.8e-4;0.45\n2.5e-4;0.9\n3e-4;1.0\n");
    const SizeDistribution s = SizeDistribution::sieve_file(f.path.string());
    CHECK(s.min_diameter() == Approx(80e-6).epsilon(1e-12));
    CHECK(s.max_diameter() == Approx(300e-6).epsilon(1e-12));
    check_sieve_counts(draw(s, 100000, 9), d, frac);
  }
  SECTION("millimetres, tab separated, no mass in one class") {
    TempFile f("mm.csv", "d [mm]\tpassing\n0.1\t0\n0.2\t0\n0.3\t1\n");
    const SizeDistribution s = SizeDistribution::sieve_file(f.path.string());
    for (double x : draw(s, 1000, 2)) {
      CHECK(x >= 0.2e-3 * (1 - 1e-12));
      CHECK(x <= 0.3e-3 * (1 + 1e-12));
    }
  }
  SECTION("a bad row names file and line") {
    TempFile f("bad.csv", "diameter [um],passing\n100,0\n150,x\n");
    try {
      SizeDistribution::sieve_file(f.path.string());
      FAIL("no error");
    } catch (const InputError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find(f.path.string() + ":3") != std::string::npos);
    }
  }
  SECTION("a missing file is an input error") {
    CHECK_THROWS_AS(SizeDistribution::sieve_file("/nonexistent/pstac_sieve.csv"), InputError);
  }
  SECTION("centimetres are centimetres") {
    TempFile f("cm.csv", "diameter [cm],passing [-]\n0.01,0\n0.02,1\n");
    CHECK(SizeDistribution::sieve_file(f.path.string()).max_diameter() == Approx(2e-4));
  }
}

TEST_CASE("sieve tables that would make impossible particles are refused", "[dem][sizes]") {
  auto refused = [](const char* name, const char* text, const char* why) {
    TempFile f(name, text);
    try {
      SizeDistribution::sieve_file(f.path.string());
      FAIL(std::string("accepted: ") + name);
    } catch (const InputError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find(f.path.string()) != std::string::npos);
      CHECK(what.find(why) != std::string::npos);
    }
  };
  refused("neg.csv", "diameter [um],passing [-]\n-100,0\n150,1\n", "must be a positive");
  refused("nounit.csv", "diameter,passing\n100,0\n150,1\n", "gives no unit");
  refused("noheader.csv", "100,0\n150,1\n", "without a header");
  refused("inch.csv", "diameter [in],passing [-]\n1,0\n2,1\n", "not a length");
  refused("percent.csv", "diameter [um],passing [-]\n100,0\n150,100\n", "in [0, 1]");
  refused("extra.csv", "diameter [um],passing [-]\n100,0,7\n150,1,8\n", "more than two");
}

TEST_CASE("size distributions: same seed, same sequence", "[dem][sizes]") {
  const SizeDistribution kinds[] = {
      SizeDistribution::normal(175e-6, 30e-6, 100e-6, 250e-6),
      SizeDistribution::lognormal(175e-6, 1.3, 100e-6, 250e-6),
      SizeDistribution::sieve({100e-6, 150e-6, 250e-6}, {0.0, 0.5, 1.0}),
  };
  for (const SizeDistribution& s : kinds) {
    const auto a = draw(s, 1000, 99), b = draw(s, 1000, 99), c = draw(s, 1000, 100);
    CHECK(a == b);
    CHECK(a != c);
  }
}

TEST_CASE("size distributions reject impossible parameters", "[dem][sizes]") {
  CHECK_THROWS_AS(SizeDistribution::normal(175e-6, 30e-6, 0.0, 250e-6), InputError);
  CHECK_THROWS_AS(SizeDistribution::normal(175e-6, 30e-6, 250e-6, 100e-6), InputError);
  CHECK_THROWS_AS(SizeDistribution::lognormal(175e-6, 0.9, 100e-6, 250e-6), InputError);
  CHECK_THROWS_AS(SizeDistribution::sieve({1e-4}, {1.0}), InputError);
  CHECK_THROWS_AS(SizeDistribution::sieve({2e-4, 1e-4}, {0.0, 1.0}), InputError);
  CHECK_THROWS_AS(SizeDistribution::sieve({1e-4, 2e-4}, {0.5, 0.5}), InputError);
}
