// The surrogate trainer, data-parallel: a network trained on all ranks of MPI_COMM_WORLD must
// equal the one trained on one rank bit for bit; and it must recover a known function from
// noisy samples.
#include "ensure_mpi.hpp"
#include "pstac_catch.hpp"
#include "studies/surrogate_network.hpp"

#include <cmath>
#include <random>
#include <string>

using namespace pstac::studies;

namespace {

int size_of(MPI_Comm c) {
  int s = 1;
  MPI_Comm_size(c, &s);
  return s;
}

// y = sin(2 x1) + x2^2 on [-1, 1]^2, with Gaussian noise of 0.02 (targets) on `n` points.
void known_function(long n, std::uint64_t seed, double noise, Eigen::MatrixXd& x,
                    Eigen::MatrixXd& t) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  x.resize(n, 2);
  t.resize(n, 1);
  for (long i = 0; i < n; ++i) {
    x(i, 0) = u(rng);
    x(i, 1) = u(rng);
    t(i, 0) = std::sin(2.0 * x(i, 0)) + x(i, 1) * x(i, 1) + noise * g(rng);
  }
}

} // namespace

TEST_CASE("data-parallel training equals one-rank training bit for bit", "[mpi][studies]") {
  Eigen::MatrixXd x, t;
  known_function(203, 5, 0.02, x, t);
  TrainSettings s;
  s.epochs = 400;
  s.learning_rate = 1e-2;
  s.l2 = 0.1;
  for (const char* opt : {"adam", "gd", "lbfgs"}) {
    s.optimizer = opt;
    SigmoidNetwork one(2, 40, 1, 9), all(2, 40, 1, 9);
    train_network(one, x, t, s, MPI_COMM_SELF);
    const TrainReport r = train_network(all, x, t, s, MPI_COMM_WORLD);
    const double diff = (one.parameters() - all.parameters()).norm() / one.parameters().norm();
    INFO(opt << " on " << size_of(MPI_COMM_WORLD) << " ranks: relative difference " << diff << ", "
             << r.seconds_per_epoch * 1e3 << " ms per epoch");
    CHECK(diff == 0.0);
    // L-BFGS counts loss-and-gradient passes, line searches included; the others one per step.
    if (std::string(opt) == "lbfgs")
      CHECK(r.epochs >= 400);
    else
      CHECK(r.epochs == 400);
  }
}

TEST_CASE("the network recovers a known function from noisy samples", "[mpi][studies]") {
  Eigen::MatrixXd x, t, xv, tv;
  known_function(300, 11, 0.02, x, t);
  known_function(200, 12, 0.0, xv, tv); // held-out, noise-free: the function itself
  const ColumnScaling sx = ColumnScaling::fit(x), st = ColumnScaling::fit(t);
  // Adam for 4000 epochs; L-BFGS for at most 1000 iterations.
  for (const char* opt : {"adam", "lbfgs"}) {
    SigmoidNetwork net(2, 30, 1, 3);
    TrainSettings s;
    s.optimizer = opt;
    s.epochs = std::string(opt) == "adam" ? 4000 : 1000;
    s.learning_rate = 1e-2;
    s.l2 = 1e-3;
    const TrainReport rep = train_network(net, sx.to_unit(x), st.to_unit(t), s, MPI_COMM_WORLD);
    const Eigen::VectorXd pred = st.from_unit(net.predict(sx.to_unit(xv))).col(0);
    const double e = nrms_percent(pred, tv.col(0)), r = pearson_r(pred, tv.col(0));
    INFO(opt << ": held-out N-RMS " << e << " %, R " << r << " after " << rep.epochs
             << " passes, loss " << rep.loss);
    // The noise alone is 0.02 on a range of about 2.8: 0.7 %.
    CHECK(e < 2.5);
    CHECK(r > 0.995);
  }
}
