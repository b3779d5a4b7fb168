#include "studies/misfit_stats.hpp"

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <cmath>
#include <numeric>
#include <random>

namespace pstac::studies {

double chi2_p_value(double chi2, double dof) {
  if (!(chi2 >= 0.0)) return 1.0;
  boost::math::chi_squared d(std::max(dof, 1.0));
  return boost::math::cdf(boost::math::complement(d, chi2));
}

double chi2_quantile_upper(double alpha, double dof) {
  boost::math::chi_squared d(std::max(dof, 1.0));
  return boost::math::quantile(boost::math::complement(d, alpha));
}

double normal_quantile_two_sided(double confidence) {
  boost::math::normal n;
  return boost::math::quantile(n, 0.5 + 0.5 * confidence);
}

namespace {

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](auto a, auto b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < idx.size();) {
    std::size_t j = i;
    while (j + 1 < idx.size() && v[idx[j + 1]] == v[idx[i]]) ++j;
    const double mean_rank = 0.5 * static_cast<double>(i + j);
    for (std::size_t k = i; k <= j; ++k) r[idx[k]] = mean_rank;
    i = j + 1;
  }
  return r;
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  if (a.size() < 2) return 0.0;
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

} // namespace

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  return pearson(ranks(x), ranks(y));
}

double permutation_p_value(const std::vector<double>& x, const std::vector<double>& y,
                           int permutations, std::uint64_t seed) {
  const std::vector<double> rx = ranks(x);
  std::vector<double> ry = ranks(y);
  const double observed = std::fabs(pearson(rx, ry));
  std::mt19937_64 rng(seed);
  int count = 0;
  for (int k = 0; k < permutations; ++k) {
    std::shuffle(ry.begin(), ry.end(), rng);
    if (std::fabs(pearson(rx, ry)) >= observed - 1e-12) ++count;
  }
  return (count + 1.0) / (permutations + 1.0);
}

MeanSe mean_se(const std::vector<double>& v) {
  MeanSe m;
  if (v.empty()) return m;
  const double n = static_cast<double>(v.size());
  m.mean = std::accumulate(v.begin(), v.end(), 0.0) / n;
  if (v.size() < 2) return m;
  double ss = 0.0;
  for (double x : v) ss += (x - m.mean) * (x - m.mean);
  m.se = std::sqrt(ss / (n - 1.0) / n);
  return m;
}

} // namespace pstac::studies
