// Statistics and the bounded least-squares fitter of the diagnosis study.
#include "pstac_catch.hpp"
#include "studies/least_squares.hpp"
#include "studies/misfit_stats.hpp"

#include <cmath>

using namespace pstac::studies;

TEST_CASE("chi-square tail and quantiles match tabulated values") {
  CHECK(chi2_quantile_upper(0.05, 1.0) == Approx(3.8415).epsilon(1e-4));
  CHECK(chi2_p_value(3.8415, 1.0) == Approx(0.05).epsilon(1e-3));
  CHECK(chi2_p_value(18.307, 10.0) == Approx(0.05).epsilon(1e-3));
  CHECK(normal_quantile_two_sided(0.95) == Approx(1.95996).epsilon(1e-5));
}

TEST_CASE("Spearman correlation and its permutation test") {
  const std::vector<double> x{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  const std::vector<double> up{2, 4, 5, 9, 11, 12, 20, 21, 30, 31};
  const std::vector<double> flat{3, 1, 4, 1, 5, 9, 2, 6, 5, 3};
  CHECK(spearman(x, up) == Approx(1.0));
  CHECK(std::fabs(spearman(x, flat)) < 0.5);
  CHECK(permutation_p_value(x, up, 2000, 7) < 0.01);
  CHECK(permutation_p_value(x, flat, 2000, 7) > 0.05);
}

TEST_CASE("least_squares finds the parameters of a nonlinear model inside the box") {
  // y = a exp(-b t) sampled without noise; a in [0, 4], b in [0, 2] mapped to the unit box.
  std::vector<double> t, y;
  for (int i = 0; i < 12; ++i) {
    t.push_back(0.25 * i);
    y.push_back(2.5 * std::exp(-0.7 * 0.25 * i));
  }
  const BatchResiduals f = [&](const std::vector<std::vector<double>>& us) {
    std::vector<std::vector<double>> out;
    for (const auto& u : us) {
      const double a = 4.0 * u[0], b = 2.0 * u[1];
      std::vector<double> r;
      for (std::size_t i = 0; i < t.size(); ++i)
        r.push_back((y[i] - a * std::exp(-b * t[i])) / 0.01);
      out.push_back(r);
    }
    return out;
  };
  LsqSettings s;
  s.fd_step = 1e-6;
  const LsqResult r = least_squares(f, {0.2, 0.9}, s);
  REQUIRE(r.ok);
  CHECK(4.0 * r.u[0] == Approx(2.5).epsilon(1e-5));
  CHECK(2.0 * r.u[1] == Approx(0.7).epsilon(1e-5));
  CHECK(r.chi2 < 1e-6);
}

TEST_CASE("least_squares stops at the box edge when the optimum lies outside") {
  const BatchResiduals f = [](const std::vector<std::vector<double>>& us) {
    std::vector<std::vector<double>> out;
    for (const auto& u : us) out.push_back({u[0] - 2.0}); // optimum at u = 2, outside [0, 1]
    return out;
  };
  const LsqResult r = least_squares(f, {0.3}, LsqSettings{});
  REQUIRE(r.ok);
  CHECK(r.u[0] == Approx(1.0));
}

TEST_CASE("least_squares reports a start point whose simulations failed") {
  const BatchResiduals f = [](const std::vector<std::vector<double>>& us) {
    return std::vector<std::vector<double>>(us.size());
  };
  CHECK_FALSE(least_squares(f, {0.5}, LsqSettings{}).ok);
}
