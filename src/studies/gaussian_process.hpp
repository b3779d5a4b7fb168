// Gaussian-process regression of one output with a Matérn 5/2 kernel (one length scale per
// input), its hyper-parameters fitted by maximising the marginal likelihood: a surrogate for
// small designs that gives an uncertainty with every prediction.
#pragma once

#include <Eigen/Dense>

namespace pstac::studies {

struct GaussianProcessHyper {
  Eigen::VectorXd length; // one per input, in the (scaled) input units
  double signal = 1.0;    // variance of the latent function
  double noise = 1e-4;    // variance of the observation noise
};

class GaussianProcess {
public:
  GaussianProcess() = default;
  // Conditions the process on rows x (samples) and targets y with the given hyper-parameters;
  // the prior mean is y's mean. Throws std::runtime_error if the kernel matrix is not positive
  // definite even with jitter.
  GaussianProcess(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                  const GaussianProcessHyper& h);

  // Hyper-parameters by maximum marginal likelihood (bounded L-BFGS on their logarithms, from
  // a few fixed starting points; the best of them kept), then conditioned on the data.
  static GaussianProcess fit(const Eigen::MatrixXd& x, const Eigen::VectorXd& y);

  // Predictive mean and standard deviation of the latent function (without the noise) at rows.
  void predict(const Eigen::MatrixXd& at, Eigen::VectorXd& mean, Eigen::VectorXd& sd) const;

  const GaussianProcessHyper& hyper() const { return hyper_; }
  const Eigen::MatrixXd& x() const { return x_; }
  const Eigen::VectorXd& y() const { return y_; }
  double log_marginal_likelihood() const { return lml_; }

private:
  Eigen::MatrixXd x_;
  Eigen::VectorXd y_, alpha_;
  double mean_ = 0.0, lml_ = 0.0;
  GaussianProcessHyper hyper_;
  Eigen::LLT<Eigen::MatrixXd> chol_;
};

// Matérn 5/2 covariance of two points with per-input length scales and signal variance.
double matern52(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& length,
                double signal);

// The negative log marginal likelihood of (x, y - mean(y)) under hyper-parameters
// theta = (log length..., log signal, log noise), and its gradient in theta; +inf where the
// kernel matrix cannot be factorised.
double gp_negative_log_likelihood(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                                  const Eigen::VectorXd& theta, Eigen::VectorXd& grad);

} // namespace pstac::studies
