// The Gaussian-process surrogate: the likelihood's gradient against finite differences, a known
// function recovered from noisy samples with the noise level found and honest error bars, and
// the operator query and proposals on top of it.
#include "pstac_catch.hpp"
#include "studies/gaussian_process.hpp"
#include "studies/process_query.hpp"
#include "studies/surrogate_network.hpp"

#include <cmath>
#include <random>

using namespace pstac::studies;

namespace {

double known(double a, double b) {
  return std::sin(2.0 * a) + b * b;
}

void samples(long n, std::uint64_t seed, double noise, Eigen::MatrixXd& x, Eigen::VectorXd& y) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  x.resize(n, 2);
  y.resize(n);
  for (long i = 0; i < n; ++i) {
    x(i, 0) = u(rng);
    x(i, 1) = u(rng);
    y(i) = known(x(i, 0), x(i, 1)) + noise * g(rng);
  }
}

} // namespace

TEST_CASE("Matern 5/2: the signal variance at zero distance, decaying with distance",
          "[studies][gp]") {
  const Eigen::Vector2d a(0.1, 0.2), b(0.6, 0.2), l(0.5, 2.0);
  CHECK(matern52(a, a, l, 2.0) == Approx(2.0));
  // r = 1 along the first input: (1 + sqrt5 + 5/3) exp(-sqrt5).
  CHECK(matern52(a, b, l, 1.0) ==
        Approx((1.0 + std::sqrt(5.0) + 5.0 / 3.0) * std::exp(-std::sqrt(5.0))));
}

TEST_CASE("the marginal likelihood's gradient matches finite differences", "[studies][gp]") {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
  samples(25, 3, 0.05, x, y);
  Eigen::VectorXd theta(4);
  theta << std::log(0.7), std::log(1.3), std::log(0.8), std::log(0.01);
  Eigen::VectorXd grad, g2;
  gp_negative_log_likelihood(x, y, theta, grad);
  for (Eigen::Index j = 0; j < theta.size(); ++j) {
    const double h = 1e-6;
    Eigen::VectorXd tp = theta, tm = theta;
    tp(j) += h;
    tm(j) -= h;
    const double fd =
        (gp_negative_log_likelihood(x, y, tp, g2) - gp_negative_log_likelihood(x, y, tm, g2)) /
        (2.0 * h);
    INFO("parameter " << j << ": analytic " << grad(j) << ", finite difference " << fd);
    CHECK(grad(j) == Approx(fd).epsilon(1e-5).margin(1e-6));
  }
}

TEST_CASE("the Gaussian process recovers a known function, its noise and honest error bars",
          "[studies][gp]") {
  // Over six realisations (one alone can be lucky or unlucky): 120 samples with noise 0.05,
  // the function itself at 300 new points each.
  const double noise = 0.05;
  double within = 0.0, noise_sd = 0.0;
  const int seeds = 6;
  for (int seed = 1; seed <= seeds; ++seed) {
    Eigen::MatrixXd x, xv;
    Eigen::VectorXd y, yv;
    samples(120, static_cast<std::uint64_t>(seed), noise, x, y);
    samples(300, static_cast<std::uint64_t>(100 + seed), 0.0, xv, yv);
    const GaussianProcess gp = GaussianProcess::fit(x, y);
    Eigen::VectorXd mean, sd;
    gp.predict(xv, mean, sd);
    const double e = nrms_percent(mean, yv);
    double in = 0.0;
    for (Eigen::Index i = 0; i < yv.size(); ++i) in += std::fabs(mean(i) - yv(i)) < 2.0 * sd(i);
    in /= static_cast<double>(yv.size());
    INFO("seed " << seed << ": held-out N-RMS " << e << " %, noise sd fitted "
                 << std::sqrt(gp.hyper().noise) << " (true " << noise << "), lengths "
                 << gp.hyper().length.transpose() << ", " << 100 * in << " % within 2 sd");
    // The noise of one sample is 1.8 % of the range (2.8): 120 samples of a smooth function
    // must predict it better than one sample measures it.
    CHECK(e < 1.8);
    within += in / seeds;
    noise_sd += std::sqrt(gp.hyper().noise) / seeds;
  }
  INFO("pooled: " << 100 * within << " % within 2 sd, mean noise sd " << noise_sd);
  // A Gaussian error falls within 2 sd 95 % of the time: the pooled bars must not be
  // overconfident; and the noise the likelihood finds is the noise that was added.
  CHECK(within > 0.9);
  CHECK(noise_sd == Approx(noise).epsilon(0.2));
}

TEST_CASE("operator query: probability within limits, the best point, proposals spread out",
          "[studies][gp][query]") {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
  samples(30, 5, 0.01, x, y);
  SurrogateModel m;
  m.kind = "gp";
  m.inputs = {"a", "b"};
  m.input_units = {"", ""};
  m.outputs = {"y"};
  m.output_units = {""};
  m.input_scaling = ColumnScaling::fit(x);
  m.output_scaling = ColumnScaling::fit(y);
  m.gps.push_back(
      GaussianProcess::fit(m.input_scaling.to_unit(x), m.output_scaling.to_unit(y).col(0)));
  // Limits: y < 0.5. Candidates on a grid.
  const std::vector<OutputLimit> limits = parse_limits("y < 0.5", m.outputs, "test");
  REQUIRE(limits.size() == 1);
  CHECK(limits[0].below);
  CHECK(limits[0].value == 0.5);
  CHECK_THROWS_WITH(parse_limits("z < 1", m.outputs, "f.ini:3"),
                    Catch::Contains("f.ini:3: 'z' is not an output"));
  CHECK_THROWS_WITH(parse_limits("y = 1", m.outputs, "f.ini:3"),
                    Catch::Contains("expected 'output < value'"));
  const int n = 21;
  Eigen::MatrixXd grid(n * n, 2);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) grid.row(i * n + j) << -1.0 + 0.1 * i, -1.0 + 0.1 * j;
  Eigen::MatrixXd sd;
  const Eigen::MatrixXd mean = m.predict(grid, sd);
  const Eigen::VectorXd p = probability_within(mean, sd, limits);
  // Far inside (a = -0.8, b = 0: y = -1) and far outside (a = 0.6, b = 1: y = 1.93).
  CHECK(p(2 * n + 10) > 0.99);
  CHECK(p(16 * n + 20) < 0.01);
  // Maximise y within the limit: the answer meets it by its mean and lies near the boundary.
  const long best = best_row(mean, p, 0, 0.9);
  REQUIRE(best >= 0);
  const double yb = known(grid(best, 0), grid(best, 1));
  INFO("best row " << best << " at " << grid.row(best) << ": y " << yb << " (predicted "
                   << mean(best, 0) << " +- " << sd(best, 0) << ")");
  CHECK(yb < 0.55);
  CHECK(yb > 0.3);
  // Proposals: on the boundary (verdict uncertain), never twice, and not all in one spot.
  const std::vector<long> prop = propose_rows(m, grid, limits, 6);
  REQUIRE(prop.size() == 6);
  double spread = 0.0;
  for (std::size_t k = 0; k < prop.size(); ++k) {
    const double yk = known(grid(prop[k], 0), grid(prop[k], 1));
    INFO("proposal " << k << " at " << grid.row(prop[k]) << ": y " << yk);
    CHECK(std::fabs(yk - 0.5) < 0.5);
    for (std::size_t q = 0; q < k; ++q) {
      CHECK(prop[q] != prop[k]);
      spread = std::max(spread, (grid.row(prop[q]) - grid.row(prop[k])).norm());
    }
  }
  CHECK(spread > 0.5);
  // A network has no uncertainty to propose by.
  SurrogateModel net = m;
  net.kind = "network";
  CHECK_THROWS_WITH(propose_rows(net, grid, limits, 2), Catch::Contains("model = gp"));
}
