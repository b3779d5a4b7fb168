// Bounded Levenberg-Marquardt on a residual vector whose evaluations come in batches (each
// batch one farm call: the Jacobian's columns are run side by side).
#pragma once

#include <functional>
#include <vector>

namespace pstac::studies {

// Evaluates residual vectors at several points of the unit box at once; an empty vector marks
// a point whose simulations failed.
using BatchResiduals =
    std::function<std::vector<std::vector<double>>(const std::vector<std::vector<double>>& u)>;

struct LsqSettings {
  double fd_step = 1e-3; // forward-difference step in unit-box coordinates
  int max_iterations = 25;
  double rel_tolerance = 1e-6; // stop when chi2 falls by less than this fraction
};

struct LsqResult {
  bool ok = false;         // false: the start point's simulations failed
  std::vector<double> u;   // best point, in [0, 1]^p
  std::vector<double> r;   // its residuals
  double chi2 = 0.0;       // sum of r^2
  std::vector<double> cov; // p x p covariance of u from (J^T J)^-1 at the best point
  std::vector<double> jac; // n x p Jacobian dr/du at the best point (row-major)
  int iterations = 0;
  int evaluations = 0;
};

// Minimises |r(u)|^2 over the box [0, 1]^p from `u0` (p = u0.size(); p = 0 just evaluates).
LsqResult least_squares(const BatchResiduals& f, std::vector<double> u0, const LsqSettings& s);

double sum_squares(const std::vector<double>& r);

} // namespace pstac::studies
