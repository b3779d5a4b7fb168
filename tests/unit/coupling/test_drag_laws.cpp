// Drag laws against their closed forms and limits: Stokes' law as the slip vanishes, the
// Schiller–Naumann correction and its meeting with Newton's regime, Di Felice reducing to
// Dallavalle's single-sphere drag in a clear fluid and raising the drag in a dense bed.
#include "coupling/drag_laws.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
using namespace pstac::coupling;

namespace {
constexpr double rho = 1000.0, mu = 1e-3, d = 1e-3; // water, a 1 mm grain
double speed_for(double re) {
  return re * mu / (rho * d);
}
} // namespace

TEST_CASE("Schiller-Naumann drag tends to Stokes' law and grows by its correction") {
  const Vec3 slip{0, 0, speed_for(1e-9)};
  const Vec3 f = schiller_naumann_force(slip, d, rho, mu);
  REQUIRE(f.z / (3 * dem::kPi * mu * d * slip.z) == Approx(1.0).epsilon(1e-6));
  REQUIRE(f.x == 0.0);
  // At Re = 1 the correction is 1.15; at Re = 100, 1 + 0.15 * 100^0.687 = 4.14.
  for (double re : {1.0, 100.0}) {
    const Vec3 s{speed_for(re), 0, 0};
    INFO("Re " << re);
    REQUIRE(schiller_naumann_force(s, d, rho, mu).x / (3 * dem::kPi * mu * d * s.x) ==
            Approx(1.0 + 0.15 * std::pow(re, 0.687)).epsilon(1e-12));
  }
  // The force is C_D rho/2 A u^2 with the tabulated C_D (Re = 10: 4.15).
  const double u = speed_for(10.0);
  REQUIRE(
      schiller_naumann_force({u, 0, 0}, d, rho, mu).x ==
      Approx(schiller_naumann_cd(10.0) * 0.5 * rho * dem::kPi * d * d / 4 * u * u).epsilon(1e-12));
  REQUIRE(schiller_naumann_cd(10.0) == Approx(4.152).epsilon(1e-3));
  // Newton's 0.44 beyond Re = 1000, within 0.4 % of the correlation's value there.
  REQUIRE(std::fabs(schiller_naumann_cd(999.999) / schiller_naumann_cd(1000.0) - 1.0) < 0.004);
}

TEST_CASE("Di Felice drag is Dallavalle's in a clear fluid and larger in a bed") {
  for (double re : {0.1, 10.0, 1000.0}) {
    const double u = speed_for(re);
    const double cd0 = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
    INFO("Re " << re);
    REQUIRE(di_felice_force({0, u, 0}, d, rho, mu, 1.0).y ==
            Approx(cd0 * 0.5 * rho * dem::kPi * d * d / 4 * u * u).epsilon(1e-12));
  }
  // The exponent: 3.7 in creeping and Newton flow, least (3.05) at Re = 10^1.5.
  REQUIRE(di_felice_chi(1e-12) == Approx(3.7).epsilon(1e-9));
  REQUIRE(di_felice_chi(std::pow(10.0, 1.5)) == Approx(3.05).epsilon(1e-12));
  REQUIRE(di_felice_chi(1e6) == Approx(3.7).epsilon(1e-3));
  // Creeping flow: F -> (pi/8) mu d eps^(1 - 3.7) 4.8^2 slip, finite at zero slip.
  const double eps = 0.4, u = speed_for(1e-10);
  REQUIRE(di_felice_force({u, 0, 0}, d, rho, mu, eps).x ==
          Approx(dem::kPi / 8 * mu * d * std::pow(eps, -2.7) * 4.8 * 4.8 * u).epsilon(1e-4));
  // In creeping flow the bed multiplies the clear-fluid drag by eps^(1 - 3.7) (11.9 at 0.4);
  // at Re = 10 the drag still grows steadily as the bed packs.
  const Vec3 slow{0, 0, speed_for(1e-10)};
  REQUIRE(di_felice_force(slow, d, rho, mu, 0.4).z / di_felice_force(slow, d, rho, mu, 1.0).z ==
          Approx(std::pow(0.4, -2.7)).epsilon(1e-4));
  const Vec3 s{0, 0, speed_for(10.0)};
  double last = 0.0;
  for (double e : {1.0, 0.8, 0.6, 0.4}) {
    const double f = di_felice_force(s, d, rho, mu, e).z;
    INFO("eps " << e);
    REQUIRE(f > last);
    last = f;
  }
}

TEST_CASE("Gidaspow drag holds Ergun's pressure gradient in a uniform bed, Wen-Yu above 0.8") {
  // A bed of fluid fraction eps at superficial velocity U: the particles' drag per mixture
  // volume over eps (model A's eps grad p = f) is Ergun's gradient.
  const double vp = dem::kPi * d * d * d / 6.0;
  for (double eps : {0.36, 0.45, 0.6, 0.79}) {
    for (double U : {1e-4, 1e-2, 0.1}) {
      const double slip = U / eps; // interstitial
      const double n = (1.0 - eps) / vp;
      const double grad = n * gidaspow_force({0, 0, slip}, d, rho, mu, eps).z / eps;
      const double ergun = 150.0 * mu * U * std::pow(1.0 - eps, 2) / (std::pow(eps, 3) * d * d) +
                           1.75 * rho * U * U * (1.0 - eps) / (std::pow(eps, 3) * d);
      INFO("eps " << eps << ", U " << U);
      REQUIRE(grad == Approx(ergun).epsilon(1e-12));
    }
  }
  // Above 0.8, Wen and Yu: (3/4) C_D eps (1 - eps) rho |slip| / d eps^-2.65 per volume with
  // Schiller-Naumann's C_D at Re = rho eps |slip| d / mu.
  const double eps = 0.9, u = speed_for(5.0);
  const double re = rho * eps * u * d / mu;
  const double beta = 0.75 * 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687)) * eps * (1.0 - eps) *
                      rho * u / d * std::pow(eps, -2.65);
  REQUIRE(gidaspow_force({u, 0, 0}, d, rho, mu, eps).x ==
          Approx(beta * vp / (1.0 - eps) * u).epsilon(1e-12));
}
