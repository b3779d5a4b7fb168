#include "studies/gaussian_process.hpp"

#include <LBFGSB.h>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace pstac::studies {

namespace {

const double sqrt5 = std::sqrt(5.0);

// Squared scaled distance sum_d ((a_d - b_d) / l_d)^2.
double scaled_distance2(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                        const Eigen::VectorXd& length) {
  return ((a - b).array() / length.array()).square().sum();
}

// Kernel matrix of the rows of x plus (noise + jitter) on the diagonal, factorised; the jitter
// grows from 1e-10 of the signal until the factorisation succeeds (false if it never does).
bool factorise(const Eigen::MatrixXd& x, const GaussianProcessHyper& h,
               Eigen::LLT<Eigen::MatrixXd>& chol, Eigen::MatrixXd* kernel = nullptr) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd k(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i <= j; ++i)
      k(i, j) = k(j, i) = matern52(x.row(i).transpose(), x.row(j).transpose(), h.length, h.signal);
  if (kernel) *kernel = k;
  for (double jitter = 1e-10; jitter <= 1e-4; jitter *= 10.0) {
    Eigen::MatrixXd kk = k;
    kk.diagonal().array() += h.noise + jitter * h.signal;
    chol.compute(kk);
    if (chol.info() == Eigen::Success) return true;
  }
  return false;
}

GaussianProcessHyper hyper_of(const Eigen::VectorXd& theta) {
  const Eigen::Index d = theta.size() - 2;
  GaussianProcessHyper h;
  h.length = theta.head(d).array().exp().matrix();
  h.signal = std::exp(theta(d));
  h.noise = std::exp(theta(d + 1));
  return h;
}

// The objective for LBFGS++, remembering the best point it was asked about: a line search that
// gives up throws, and the solver's own vector is then not necessarily its best.
struct Objective {
  const Eigen::MatrixXd& x;
  const Eigen::VectorXd& y;
  double best = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_theta;
  double operator()(const Eigen::VectorXd& theta, Eigen::VectorXd& grad) {
    const double f = gp_negative_log_likelihood(x, y, theta, grad);
    if (f < best) {
      best = f;
      best_theta = theta;
    }
    return f;
  }
};

} // namespace

double matern52(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& length,
                double signal) {
  const double r = std::sqrt(scaled_distance2(a, b, length));
  return signal * (1.0 + sqrt5 * r + 5.0 / 3.0 * r * r) * std::exp(-sqrt5 * r);
}

double gp_negative_log_likelihood(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                  const Eigen::VectorXd& theta, Eigen::VectorXd& grad) {
  const Eigen::Index n = x.rows(), d = x.cols();
  const GaussianProcessHyper h = hyper_of(theta);
  grad = Eigen::VectorXd::Zero(theta.size());
  Eigen::LLT<Eigen::MatrixXd> chol;
  Eigen::MatrixXd k;
  if (!factorise(x, h, chol, &k)) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd yc = y.array() - y.mean();
  const Eigen::VectorXd alpha = chol.solve(yc);
  const Eigen::MatrixXd l = chol.matrixL();
  const double nll = 0.5 * yc.dot(alpha) + l.diagonal().array().log().sum() +
                     0.5 * static_cast<double>(n) * std::log(2.0 * std::numbers::pi);
  // d nll / d theta_j = -1/2 tr((alpha alpha^T - K^-1) dK/dtheta_j).
  const Eigen::MatrixXd w = alpha * alpha.transpose() - chol.solve(Eigen::MatrixXd::Identity(n, n));
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::VectorXd delta = (x.row(i) - x.row(j)).transpose();
      const double r = std::sqrt(((delta.array() / h.length.array()).square()).sum());
      // dk/dlog(l_d) = signal 5/3 (1 + sqrt5 r) exp(-sqrt5 r) delta_d^2 / l_d^2.
      const double common = h.signal * 5.0 / 3.0 * (1.0 + sqrt5 * r) * std::exp(-sqrt5 * r);
      for (Eigen::Index c = 0; c < d; ++c)
        grad(c) -= 0.5 * w(i, j) * common * delta(c) * delta(c) / (h.length(c) * h.length(c));
      grad(d) -= 0.5 * w(i, j) * k(i, j); // dk/dlog(signal) = k
    }
  grad(d + 1) = -0.5 * h.noise * w.trace(); // dK/dlog(noise) = noise I
  return nll;
}

GaussianProcess::GaussianProcess(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                 const GaussianProcessHyper& h)
    : x_(x), y_(y), mean_(y.size() ? y.mean() : 0.0), hyper_(h) {
  if (!factorise(x_, hyper_, chol_))
    throw std::runtime_error("Gaussian process: the kernel matrix is not positive definite");
  alpha_ = chol_.solve((y_.array() - mean_).matrix());
  lml_ = -0.5 * (y_.array() - mean_).matrix().dot(alpha_) -
         Eigen::MatrixXd(chol_.matrixL()).diagonal().array().log().sum() -
         0.5 * static_cast<double>(x_.rows()) * std::log(2.0 * std::numbers::pi);
}

GaussianProcess GaussianProcess::fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  const Eigen::Index d = x.cols();
  const double var = y.size() > 1 ? (y.array() - y.mean()).square().mean() : 0.0;
  // The inputs are scaled to [-1, 1] and the outputs to about that: the bounds cover length
  // scales from a fiftieth of the range to far beyond it, and noise from none to all.
  Eigen::VectorXd lb(d + 2), ub(d + 2);
  lb.head(d).setConstant(std::log(0.02));
  ub.head(d).setConstant(std::log(50.0));
  lb(d) = std::log(1e-4);
  ub(d) = std::log(1e4); // long length scales of a near-polynomial output need a large variance
  lb(d + 1) = std::log(1e-8);
  ub(d + 1) = std::log(1.0);
  if (!(var > 1e-20)) { // a constant output: nothing to learn
    GaussianProcessHyper h;
    h.length = Eigen::VectorXd::Ones(d);
    h.signal = 1e-4;
    h.noise = 1e-8;
    return GaussianProcess(x, y, h);
  }
  Objective obj{x, y, std::numeric_limits<double>::infinity(), {}};
  LBFGSpp::LBFGSBParam<double> param;
  param.epsilon = 1e-6;
  param.max_iterations = 300;
  for (const double l0 : {0.3, 1.0, 3.0}) {
    Eigen::VectorXd theta(d + 2);
    theta.head(d).setConstant(std::log(l0));
    theta(d) = std::clamp(std::log(var), lb(d), ub(d));
    theta(d + 1) = std::clamp(std::log(0.01 * var), lb(d + 1), ub(d + 1));
    LBFGSpp::LBFGSBSolver<double> solver(param);
    double f = 0.0;
    try {
      solver.minimize(obj, theta, f, lb, ub);
    } catch (const std::exception&) {
      // A line search that cannot improve further: the best point seen is kept.
    }
  }
  if (!std::isfinite(obj.best))
    throw std::runtime_error("Gaussian process: no hyper-parameters give a positive definite "
                             "kernel matrix");
  return GaussianProcess(x, y, hyper_of(obj.best_theta));
}

void GaussianProcess::predict(const Eigen::MatrixXd& at, Eigen::VectorXd& mean,
                              Eigen::VectorXd& sd) const {
  const Eigen::Index m = at.rows(), n = x_.rows();
  mean.resize(m);
  sd.resize(m);
  Eigen::VectorXd ks(n);
  for (Eigen::Index p = 0; p < m; ++p) {
    for (Eigen::Index i = 0; i < n; ++i)
      ks(i) = matern52(at.row(p).transpose(), x_.row(i).transpose(), hyper_.length, hyper_.signal);
    mean(p) = mean_ + ks.dot(alpha_);
    const Eigen::VectorXd v = chol_.matrixL().solve(ks);
    sd(p) = std::sqrt(std::max(0.0, hyper_.signal - v.squaredNorm()));
  }
}

} // namespace pstac::studies
