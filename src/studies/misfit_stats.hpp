// Statistics of a misfit: chi-square tail probability, rank correlation and its permutation
// test, mean and standard error.
#pragma once

#include <cstdint>
#include <vector>

namespace pstac::studies {

// P(X >= chi2) for X chi-square with `dof` degrees of freedom (1 for dof <= 0).
double chi2_p_value(double chi2, double dof);
// The chi-square value with upper tail probability `alpha` (3.841 for dof 1, alpha 0.05).
double chi2_quantile_upper(double alpha, double dof);
// Two-sided normal quantile: 1.96 for confidence 0.95.
double normal_quantile_two_sided(double confidence);

// Spearman rank correlation of x and y (ties get mean ranks); 0 when either is constant.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

// Two-sided permutation test of |spearman(x, y)|: the fraction of `permutations` seeded
// shuffles of y whose |correlation| reaches the observed one ((count + 1)/(n + 1)).
double permutation_p_value(const std::vector<double>& x, const std::vector<double>& y,
                           int permutations, std::uint64_t seed);

struct MeanSe {
  double mean = 0.0, se = 0.0; // se: standard deviation / sqrt(n) (0 for n < 2)
};
MeanSe mean_se(const std::vector<double>& v);

} // namespace pstac::studies
