#include "pstac_catch.hpp"
#include "scenarios/flow_energy.hpp"

#include <cmath>

using namespace pstac::scenarios;

TEST_CASE("flow energy gradient is the blade's power over its descent rate (eq. 6.5)",
          "[scenarios][rheometer]") {
  // 48 mm blade at 100 mm/s along -5 deg: the power F |v_ax| + T |omega| per |v_ax| must equal
  // T / (R tan|alpha|) + F for any F and T.
  const double R = 0.024, alpha = -5.0 * M_PI / 180.0, tip = 0.1;
  const double omega = tip * std::cos(alpha) / R, v_ax = tip * std::sin(alpha);
  const double F = 0.7, T = 3.1e-3;
  const double from_power = (F * std::fabs(v_ax) + T * std::fabs(omega)) / std::fabs(v_ax);
  CHECK(energy_gradient(F, T, R, alpha) == Approx(from_power).epsilon(1e-12));
  CHECK(energy_gradient(F, T, R, -alpha) == Approx(from_power).epsilon(1e-12));
  CHECK(energy_gradient(0.0, 1e-3, R, alpha) == Approx(1e-3 / (R * std::tan(5.0 * M_PI / 180.0))));
  CHECK_THROWS(energy_gradient(F, T, R, 0.0));
}

TEST_CASE("line fit and normalised RMS error of the fill-height study", "[scenarios][rheometer]") {
  const std::vector<double> x = {0.0, 1.0, 2.0, 3.0};
  const LineFit f = fit_line(x, {1.0, 3.0, 5.0, 7.0});
  REQUIRE(f.valid);
  CHECK(f.slope == Approx(2.0));
  CHECK(f.intercept == Approx(1.0));
  CHECK_FALSE(fit_line({1.0, 1.0}, {0.0, 2.0}).valid);
  // Reference rises 0..6 over x 0..3; the curve is 0.6 above it everywhere: 10 % of the range.
  const std::vector<double> xr = {3.0, 2.0, 1.0, 0.0}, yr = {6.0, 4.0, 2.0, 0.0};
  CHECK(nrms_percent(x, {0.6, 2.6, 4.6, 6.6}, xr, yr) == Approx(10.0));
  CHECK(nrms_percent(x, {0.0, 2.0, 4.0, 6.0}, xr, yr) == Approx(0.0).margin(1e-12));
  // Only the shared range counts.
  CHECK(nrms_percent({2.0, 3.0, 4.0, 5.0}, {4.6, 6.6, 99.0, 99.0}, xr, yr) ==
        Approx(100.0 * 0.6 / 2.0));
  CHECK(nrms_percent({10.0, 11.0}, {1.0, 1.0}, xr, yr) == -1.0);
}
