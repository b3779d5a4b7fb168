#include "studies/surrogate_network.hpp"

#include <LBFGS.h>
#include <chrono>
#include <cmath>
#include <random>

namespace pstac::studies {

ColumnScaling ColumnScaling::fit(const Eigen::MatrixXd& rows) {
  ColumnScaling s;
  s.lo = rows.colwise().minCoeff().transpose();
  s.hi = rows.colwise().maxCoeff().transpose();
  return s;
}

Eigen::MatrixXd ColumnScaling::to_unit(const Eigen::MatrixXd& rows) const {
  Eigen::MatrixXd u(rows.rows(), rows.cols());
  for (Eigen::Index c = 0; c < rows.cols(); ++c) {
    const double span = hi(c) - lo(c);
    if (span > 0.0)
      u.col(c) = ((rows.col(c).array() - lo(c)) * (2.0 / span) - 1.0).matrix();
    else
      u.col(c).setZero();
  }
  return u;
}

Eigen::MatrixXd ColumnScaling::from_unit(const Eigen::MatrixXd& rows) const {
  Eigen::MatrixXd v(rows.rows(), rows.cols());
  for (Eigen::Index c = 0; c < rows.cols(); ++c)
    v.col(c) = ((rows.col(c).array() + 1.0) * (0.5 * (hi(c) - lo(c))) + lo(c)).matrix();
  return v;
}

SigmoidNetwork::SigmoidNetwork(int inputs, int hidden, int outputs, std::uint64_t seed)
    : w1_(hidden, inputs), w2_(outputs, hidden), b1_(Eigen::VectorXd::Zero(hidden)),
      b2_(Eigen::VectorXd::Zero(outputs)) {
  std::mt19937_64 rng(seed);
  auto uniform = [&rng](double a) {
    return a * (2.0 * static_cast<double>(rng() >> 11) * std::ldexp(1.0, -53) - 1.0);
  };
  const double a1 = std::sqrt(6.0 / (inputs + hidden)), a2 = std::sqrt(6.0 / (hidden + outputs));
  for (Eigen::Index j = 0; j < w1_.cols(); ++j)
    for (Eigen::Index i = 0; i < w1_.rows(); ++i) w1_(i, j) = uniform(a1);
  for (Eigen::Index j = 0; j < w2_.cols(); ++j)
    for (Eigen::Index i = 0; i < w2_.rows(); ++i) w2_(i, j) = uniform(a2);
}

namespace {
Eigen::MatrixXd sigmoid(const Eigen::MatrixXd& z) {
  return (1.0 / (1.0 + (-z.array()).exp())).matrix();
}
} // namespace

Eigen::MatrixXd SigmoidNetwork::predict(const Eigen::MatrixXd& x) const {
  const Eigen::MatrixXd h = sigmoid((x * w1_.transpose()).rowwise() + b1_.transpose());
  return (h * w2_.transpose()).rowwise() + b2_.transpose();
}

double SigmoidNetwork::sum_squared_error(const Eigen::MatrixXd& x, const Eigen::MatrixXd& t,
                                         Eigen::VectorXd& grad) const {
  const Eigen::MatrixXd h = sigmoid((x * w1_.transpose()).rowwise() + b1_.transpose());
  const Eigen::MatrixXd y = (h * w2_.transpose()).rowwise() + b2_.transpose();
  const Eigen::MatrixXd e = y - t; // n x outputs
  // Back-propagation: output layer, then the hidden layer through the sigmoid's derivative.
  const Eigen::MatrixXd gw2 = e.transpose() * h;
  const Eigen::VectorXd gb2 = e.colwise().sum().transpose();
  const Eigen::MatrixXd dh = ((e * w2_).array() * h.array() * (1.0 - h.array())).matrix();
  const Eigen::MatrixXd gw1 = dh.transpose() * x;
  const Eigen::VectorXd gb1 = dh.colwise().sum().transpose();
  Eigen::Index k = 0;
  auto add = [&](const Eigen::MatrixXd& m) {
    grad.segment(k, m.size()) += Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
    k += m.size();
  };
  add(gw1);
  add(gb1);
  add(gw2);
  add(gb2);
  return 0.5 * e.squaredNorm();
}

Eigen::VectorXd SigmoidNetwork::parameters() const {
  Eigen::VectorXd p(w1_.size() + b1_.size() + w2_.size() + b2_.size());
  p << Eigen::Map<const Eigen::VectorXd>(w1_.data(), w1_.size()), b1_,
      Eigen::Map<const Eigen::VectorXd>(w2_.data(), w2_.size()), b2_;
  return p;
}

void SigmoidNetwork::set_parameters(const Eigen::VectorXd& p) {
  Eigen::Index k = 0;
  auto take = [&](auto& m) {
    Eigen::Map<Eigen::VectorXd>(m.data(), m.size()) = p.segment(k, m.size());
    k += m.size();
  };
  take(w1_);
  take(b1_);
  take(w2_);
  take(b2_);
}

Eigen::VectorXd SigmoidNetwork::weight_mask() const {
  Eigen::VectorXd m(w1_.size() + b1_.size() + w2_.size() + b2_.size());
  m << Eigen::VectorXd::Ones(w1_.size()), Eigen::VectorXd::Zero(b1_.size()),
      Eigen::VectorXd::Ones(w2_.size()), Eigen::VectorXd::Zero(b2_.size());
  return m;
}

TrainReport train_network(SigmoidNetwork& net, const Eigen::MatrixXd& x, const Eigen::MatrixXd& t,
                          const TrainSettings& s, MPI_Comm comm) {
  const auto t0 = std::chrono::steady_clock::now();
  int rank = 0, size = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  Eigen::VectorXd p = net.parameters();
  const Eigen::Index np = p.size();
  const Eigen::VectorXd mask = net.weight_mask();
  const Eigen::Index rows = x.rows();
  const double n = static_cast<double>(std::max<Eigen::Index>(1, rows));
  const Eigen::Index blocks = std::max<Eigen::Index>(1, std::min<Eigen::Index>(64, rows));
  auto first_row = [&](Eigen::Index b) { return b * rows / blocks; };
  // Per block: the gradient sums and the squared error, one column each.
  Eigen::MatrixXd sums(np + 1, blocks);
  Eigen::VectorXd g(np);
  TrainReport r;
  // The loss (mean squared error / 2 plus the penalty) and its gradient at q: one full-batch
  // pass, the same bits on every rank and rank count.
  auto loss_and_gradient = [&](const Eigen::VectorXd& q, Eigen::VectorXd& grad) {
    net.set_parameters(q);
    sums.setZero();
    for (Eigen::Index b = rank; b < blocks; b += size) {
      const Eigen::Index r0 = first_row(b), nr = first_row(b + 1) - r0;
      g.setZero();
      const double sse =
          nr > 0 ? net.sum_squared_error(x.middleRows(r0, nr), t.middleRows(r0, nr), g) : 0.0;
      sums.col(b) << g, sse;
    }
    if (size > 1)
      MPI_Allreduce(MPI_IN_PLACE, sums.data(), static_cast<int>(sums.size()), MPI_DOUBLE, MPI_SUM,
                    comm);
    Eigen::VectorXd total = Eigen::VectorXd::Zero(np + 1);
    for (Eigen::Index b = 0; b < blocks; ++b) total += sums.col(b); // block order, every rank
    grad = total.head(np) / n + (s.l2 / n) * mask.cwiseProduct(q);
    ++r.epochs;
    return total(np) / n + 0.5 * (s.l2 / n) * mask.cwiseProduct(q).squaredNorm();
  };
  Eigen::VectorXd grad(np);
  if (s.optimizer == "lbfgs") {
    // Full-batch L-BFGS; an epoch is one loss-and-gradient pass (line searches included).
    LBFGSpp::LBFGSParam<double> param;
    param.max_iterations = static_cast<int>(std::min<long>(s.epochs, 1L << 30));
    param.epsilon = 1e-10;
    param.past = s.tolerance > 0.0 ? 1 : 0;
    param.delta = s.tolerance;
    LBFGSpp::LBFGSSolver<double> solver(param);
    double best = INFINITY;
    Eigen::VectorXd best_p = p;
    auto objective = [&](const Eigen::VectorXd& q, Eigen::VectorXd& gq) {
      const double f = loss_and_gradient(q, gq);
      if (f < best) {
        best = f;
        best_p = q;
      }
      return f;
    };
    double f = 0.0;
    try {
      solver.minimize(objective, p, f);
    } catch (const std::exception&) {
      // The line search found no further decrease (round-off near a minimum): keep the best.
    }
    p = best_p;
    r.loss = best;
  } else {
    Eigen::VectorXd m = Eigen::VectorXd::Zero(np), v = m;
    const double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
    double last = INFINITY;
    for (long epoch = 1; epoch <= s.epochs; ++epoch) {
      const double loss = loss_and_gradient(p, grad);
      if (s.optimizer == "gd") {
        p -= s.learning_rate * grad;
      } else {
        m = beta1 * m + (1.0 - beta1) * grad;
        v = beta2 * v + (1.0 - beta2) * grad.cwiseProduct(grad);
        const double c1 = 1.0 - std::pow(beta1, static_cast<double>(epoch));
        const double c2 = 1.0 - std::pow(beta2, static_cast<double>(epoch));
        p.array() -= s.learning_rate * (m.array() / c1) / ((v.array() / c2).sqrt() + eps);
      }
      r.loss = loss;
      if (s.tolerance > 0.0 && std::fabs(last - loss) <= s.tolerance * std::fabs(loss)) break;
      last = loss;
    }
  }
  net.set_parameters(p);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.seconds_per_epoch = r.epochs > 0 ? r.seconds / static_cast<double>(r.epochs) : 0.0;
  return r;
}

double nrms_percent(const Eigen::VectorXd& predicted, const Eigen::VectorXd& reference,
                    double range) {
  if (!(range > 0.0)) range = reference.maxCoeff() - reference.minCoeff();
  const double rms = std::sqrt((predicted - reference).squaredNorm() /
                               static_cast<double>(std::max<Eigen::Index>(1, reference.size())));
  return range > 0.0 ? 100.0 * rms / range : NAN;
}

double pearson_r(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::ArrayXd da = a.array() - a.mean(), db = b.array() - b.mean();
  const double den = std::sqrt((da * da).sum() * (db * db).sum());
  return den > 0.0 ? (da * db).sum() / den : NAN;
}

} // namespace pstac::studies
