#include "studies/least_squares.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace pstac::studies {

double sum_squares(const std::vector<double>& r) {
  double s = 0.0;
  for (double x : r) s += x * x;
  return s;
}

namespace {

// Forward differences toward the inside of the box; the columns run as one batch.
bool jacobian(const BatchResiduals& f, const std::vector<double>& u, const std::vector<double>& r,
              double h, Eigen::MatrixXd& J, int& evaluations) {
  const std::size_t p = u.size();
  std::vector<std::vector<double>> pts(p, u);
  std::vector<double> step(p);
  for (std::size_t k = 0; k < p; ++k) {
    step[k] = u[k] + h <= 1.0 ? h : -h;
    pts[k][k] += step[k];
  }
  const auto rs = f(pts);
  evaluations += static_cast<int>(p);
  J.resize(static_cast<Eigen::Index>(r.size()), static_cast<Eigen::Index>(p));
  for (std::size_t k = 0; k < p; ++k) {
    if (rs[k].size() != r.size()) return false;
    for (std::size_t i = 0; i < r.size(); ++i) J(i, k) = (rs[k][i] - r[i]) / step[k];
  }
  return true;
}

} // namespace

LsqResult least_squares(const BatchResiduals& f, std::vector<double> u0, const LsqSettings& s) {
  LsqResult res;
  for (double& x : u0) x = std::clamp(x, 0.0, 1.0);
  auto first = f({u0});
  res.evaluations = 1;
  if (first.empty() || first[0].empty()) return res;
  res.ok = true;
  res.u = u0;
  res.r = first[0];
  res.chi2 = sum_squares(res.r);
  const std::size_t p = u0.size();
  if (p == 0) return res;
  double lambda = 1e-3;
  Eigen::MatrixXd J;
  for (int it = 0; it < s.max_iterations; ++it) {
    res.iterations = it + 1;
    if (!jacobian(f, res.u, res.r, s.fd_step, J, res.evaluations)) break;
    const Eigen::Map<const Eigen::VectorXd> r(res.r.data(),
                                              static_cast<Eigen::Index>(res.r.size()));
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::MatrixXd M = A;
      for (Eigen::Index k = 0; k < M.rows(); ++k) M(k, k) += lambda * std::max(A(k, k), 1e-12);
      const Eigen::VectorXd delta = M.ldlt().solve(-g);
      std::vector<double> u1 = res.u;
      double moved = 0.0;
      for (std::size_t k = 0; k < p; ++k) {
        u1[k] = std::clamp(res.u[k] + delta(static_cast<Eigen::Index>(k)), 0.0, 1.0);
        moved = std::max(moved, std::fabs(u1[k] - res.u[k]));
      }
      if (moved < 1e-9) break; // pinned against the box: nowhere to go
      const auto r1 = f({u1});
      ++res.evaluations;
      const double c1 = r1.empty() || r1[0].empty() ? INFINITY : sum_squares(r1[0]);
      if (c1 < res.chi2) {
        const double gain = (res.chi2 - c1) / std::max(res.chi2, 1e-300);
        res.u = u1;
        res.r = r1[0];
        res.chi2 = c1;
        lambda = std::max(lambda / 3.0, 1e-9);
        improved = true;
        if (gain < s.rel_tolerance) it = s.max_iterations; // converged
      } else {
        lambda *= 4.0;
      }
    }
    if (!improved) break;
  }
  // Covariance at the best point (J^T J)^-1 (the residuals are already standardised). Where
  // the Jacobian's runs fail there, none is reported (an older one would be at another point);
  // the farm's cache answers the runs when the last iteration already took them.
  if (jacobian(f, res.u, res.r, s.fd_step, J, res.evaluations)) {
    const Eigen::MatrixXd A = J.transpose() * J;
    Eigen::MatrixXd C = A.completeOrthogonalDecomposition().pseudoInverse();
    res.jac.assign(res.r.size() * p, 0.0);
    for (std::size_t i = 0; i < res.r.size(); ++i)
      for (std::size_t k = 0; k < p; ++k)
        res.jac[i * p + k] = J(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
    res.cov.assign(p * p, 0.0);
    for (std::size_t a = 0; a < p; ++a)
      for (std::size_t b = 0; b < p; ++b)
        res.cov[a * p + b] = C(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  }
  return res;
}

} // namespace pstac::studies
