#include "dem/size_distribution.hpp"

#include "core/error.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace pstac::dem {

SizeDistribution SizeDistribution::mono(double d) {
  SizeDistribution s;
  s.kind_ = Kind::Mono;
  s.a_ = d;
  s.d_min_ = s.d_max_ = d;
  return s;
}

SizeDistribution SizeDistribution::normal(double mean, double stddev, double d_min, double d_max) {
  if (!(d_min > 0.0 && d_max >= d_min))
    throw InputError("normal size distribution needs 0 < d_min <= d_max");
  SizeDistribution s;
  s.kind_ = Kind::Normal;
  s.a_ = mean;
  s.b_ = stddev;
  s.d_min_ = d_min;
  s.d_max_ = d_max;
  return s;
}

SizeDistribution SizeDistribution::lognormal(double median, double geo_std, double d_min,
                                             double d_max) {
  if (!(median > 0.0 && geo_std >= 1.0 && d_min > 0.0 && d_max >= d_min))
    throw InputError("log-normal size distribution needs median > 0, geometric std >= 1 and "
                     "0 < d_min <= d_max");
  SizeDistribution s;
  s.kind_ = Kind::LogNormal;
  s.a_ = std::log(median);
  s.b_ = std::log(geo_std);
  s.d_min_ = d_min;
  s.d_max_ = d_max;
  return s;
}

SizeDistribution SizeDistribution::sieve(std::vector<double> d, std::vector<double> passing) {
  if (d.size() < 2 || d.size() != passing.size())
    throw InputError("sieve table needs at least two rows of (diameter, passing)");
  for (std::size_t i = 1; i < d.size(); ++i)
    if (!(d[i] > d[i - 1]) || passing[i] < passing[i - 1])
      throw InputError("sieve table must have increasing diameters and non-decreasing passing");
  SizeDistribution s;
  s.kind_ = Kind::Sieve;
  s.edges_ = d;
  // Mass fraction in class k -> number fraction ∝ mass / mean-size^3.
  std::vector<double> number(d.size() - 1);
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < d.size(); ++k) {
    const double dm = 0.5 * (d[k] + d[k + 1]);
    number[k] = (passing[k + 1] - passing[k]) / (dm * dm * dm);
    total += number[k];
  }
  if (!(total > 0.0)) throw InputError("sieve table has no mass in any class");
  s.cdf_.assign(1, 0.0);
  for (double nk : number) s.cdf_.push_back(s.cdf_.back() + nk / total);
  s.d_min_ = d.front();
  s.d_max_ = d.back();
  return s;
}

namespace {

// The diameter unit named in a sieve table's header ("diameter [um], passing [-]"): its factor
// to metres; throws InputError naming the line for a header without a length unit.
double diameter_unit(const std::string& header, const std::string& where) {
  const auto open = header.find('['), close = header.find(']');
  if (open == std::string::npos || close == std::string::npos || close < open)
    throw InputError(where + ": the header '" + header +
                     "' gives no unit for the diameter: write 'diameter [um], passing [-]' "
                     "(m, cm, mm or um)");
  const std::string unit = header.substr(open + 1, close - open - 1);
  if (unit == "m") return 1.0;
  if (unit == "cm") return 1e-2;
  if (unit == "mm") return 1e-3;
  if (unit == "um" || unit == "\u00b5m" || unit == "\u03bcm") return 1e-6;
  throw InputError(where + ": the diameter unit '[" + unit +
                   "]' is not a length pstac knows (m, cm, mm or um)");
}

} // namespace

SizeDistribution SizeDistribution::sieve_file(const std::string& path) {
  std::ifstream file(path);
  if (!file) throw InputError(path + ": cannot open sieve table");
  std::ostringstream text;
  text << file.rdbuf();
  return sieve_text(text.str(), path);
}

SizeDistribution SizeDistribution::sieve_text(const std::string& text, const std::string& path) {
  std::istringstream in(text);
  std::string line;
  std::vector<double> d, p;
  double scale = 0.0; // set by the header, which must come first
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(lineno);
    std::string fields = line;
    for (char& c : fields)
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    std::istringstream row(fields);
    double a = 0.0, b = 0.0;
    const bool numbers = static_cast<bool>(row >> a >> b);
    // The header is a line before the first row that is not two numbers (a letter test would
    // take rows in exponent notation, "1e-4,0.1", for headers).
    if (scale == 0.0) {
      if (numbers)
        throw InputError(where + ": the table starts without a header naming the diameter's "
                                 "unit ('diameter [um], passing [-]')");
      scale = diameter_unit(line, where);
      continue;
    }
    if (!numbers) throw InputError(where + ": expected two numbers (diameter, passing fraction)");
    std::string extra;
    if (row >> extra)
      throw InputError(where + ": more than two columns (diameter, passing fraction)");
    if (!(a > 0.0) || !std::isfinite(a))
      throw InputError(where + ": the diameter must be a positive number");
    if (!(b >= 0.0 && b <= 1.0))
      throw InputError(where + ": the passing fraction must lie in [0, 1] (a fraction, not %)");
    d.push_back(a * scale);
    p.push_back(b);
  }
  try {
    return sieve(d, p);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

double SizeDistribution::sample(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  switch (kind_) {
  case Kind::Mono:
    return a_;
  case Kind::Normal:
  case Kind::LogNormal: {
    std::normal_distribution<double> g(0.0, 1.0);
    for (int attempt = 0; attempt < 100000; ++attempt) {
      const double z = g(rng);
      const double d = kind_ == Kind::Normal ? a_ + b_ * z : std::exp(a_ + b_ * z);
      if (d >= d_min_ && d <= d_max_) return d;
    }
    throw InputError("size distribution: truncation range holds almost no probability");
  }
  case Kind::Sieve: {
    const double q = u(rng);
    std::size_t k = 0;
    while (k + 2 < cdf_.size() && cdf_[k + 1] < q) ++k;
    // Uniform in d within the class.
    return edges_[k] + u(rng) * (edges_[k + 1] - edges_[k]);
  }
  }
  return a_;
}

} // namespace pstac::dem
