// The micro-slip tangential law against Mindlin–Deresiewicz's closed forms at constant normal
// load: virgin loading, Masing unloading, the closed hysteresis loop and its dissipated
// energy; and what it does when the normal load falls.
#include "dem/contact/tangential_microslip.hpp"
#include "pstac_catch.hpp"

#include <cmath>
#include <vector>

using namespace pstac;
using namespace pstac::dem;

namespace {

constexpr double kK0 = 2.0e5; // no-slip stiffness (N/m)
constexpr double kL = 1.0;    // Coulomb limit mu |Fn| (N)
const Vec3 kN{0.0, 0.0, 1.0};
// Displacement at which virgin loading reaches the limit: s* = 3 L / (2 k0) = 7.5 um.
const double kSStar = 1.5 * kL / kK0;

// Virgin curve T(s) = L (1 - (1 - s/s*)^{3/2}) for 0 <= s <= s*, and its inverse.
double virgin(double s) {
  return s >= kSStar ? kL : kL * (1.0 - std::pow(1.0 - s / kSStar, 1.5));
}
// Masing branch from the turning point (s1, T1), travelling back by u = s1 - s >= 0.
double unloading(double t1, double u) {
  const double v = std::min(u / (2.0 * kSStar), 1.0);
  return t1 - 2.0 * kL * (1.0 - std::pow(1.0 - v, 1.5));
}

// Drives the contact point along x by `ds` in `n` equal steps; returns the resisting force
// -F_x after each step (the force on the moving body is along -x for positive motion).
struct Drive {
  Vec3 fe, ms;
  double limit = kL, gt = 0.0, k0 = kK0;
  std::vector<double> s, t;
  double pos = 0.0;
  void move(double ds, int n) {
    const double dt = 1e-6;
    const Vec3 v{ds / n / dt, 0.0, 0.0};
    for (int k = 0; k < n; ++k) {
      const TangentialResult r = tangential_microslip(k0, gt, limit, kN, v, dt, fe, ms);
      pos += ds / n;
      s.push_back(pos);
      t.push_back(-r.force.x);
    }
  }
};

} // namespace

TEST_CASE("micro-slip virgin loading follows Mindlin-Deresiewicz", "[dem][contact][microslip]") {
  Drive d;
  d.move(1.2 * kSStar, 24000);
  double worst = 0.0;
  for (std::size_t k = 0; k < d.s.size(); ++k)
    worst = std::max(worst, std::fabs(d.t[k] - virgin(d.s[k])));
  CAPTURE(worst);
  CHECK(worst < 2e-3 * kL);
  // Initial stiffness is the no-slip one, and it is gone at the limit.
  CHECK(d.t[0] / d.s[0] == Approx(kK0).epsilon(1e-3));
  CHECK(d.t.back() == Approx(kL).epsilon(1e-12));
}

TEST_CASE("micro-slip unloading follows Masing's rule and the loop closes",
          "[dem][contact][microslip]") {
  // Load to s1 = 0.6 s*, back to -s1, then forward to s1 again: the loop closes at T1.
  const double s1 = 0.6 * kSStar;
  Drive d;
  d.move(s1, 12000);
  const double t1 = d.t.back();
  CHECK(t1 == Approx(virgin(s1)).epsilon(2e-3));
  const std::size_t turn = d.s.size();
  d.move(-2.0 * s1, 24000);
  double worst = 0.0;
  for (std::size_t k = turn; k < d.s.size(); ++k)
    worst = std::max(worst, std::fabs(d.t[k] - unloading(t1, s1 - d.s[k])));
  CAPTURE(worst, t1, d.t.back());
  CHECK(worst < 2e-3 * kL);
  CHECK(d.t.back() == Approx(-t1).epsilon(3e-3)); // Masing: the mirror point
  const std::size_t back = d.s.size();
  d.move(2.0 * s1, 24000);
  CHECK(d.t.back() == Approx(t1).epsilon(3e-3)); // the loop closes

  // Energy dissipated in the cycle s1 -> -s1 -> s1, the work of the driver (the loop's area,
  // the reloading branch lying above the unloading one), against the area between the
  // closed-form Masing branches by quadrature.
  double loop = 0.0;
  for (std::size_t k = turn + 1; k < d.s.size(); ++k)
    loop += 0.5 * (d.t[k] + d.t[k - 1]) * (d.s[k] - d.s[k - 1]);
  double closed = 0.0;
  const int m = 200000;
  for (int k = 0; k < m; ++k) {
    const double u = (k + 0.5) * 2.0 * s1 / m;      // s = s1 - u
    const double down = unloading(t1, u);           // T on the way down
    const double up = -unloading(t1, 2.0 * s1 - u); // T on the way up at the same s
    closed += (up - down) * 2.0 * s1 / m;
  }
  CAPTURE(loop, closed, back);
  CHECK(closed > 0.0);
  CHECK(loop == Approx(closed).epsilon(5e-3));
}

TEST_CASE("micro-slip force shrinks with the contact and never exceeds the limit",
          "[dem][contact][microslip]") {
  Drive d;
  d.move(0.5 * kSStar, 5000);
  const double t0 = d.t.back();
  // The contact shrinks (k0 = 8 G* a falls to 0.8 of its value) with no tangential motion:
  // the force falls with it.
  d.k0 = 0.8 * kK0;
  d.move(0.0, 10);
  CHECK(d.t.back() == Approx(0.8 * t0).epsilon(1e-12));
  // The limit falls below the force (the normal load drops faster than a): capped at it.
  d.limit = 0.3 * kL;
  d.move(0.0, 1);
  CHECK(d.t.back() == Approx(0.3 * kL).epsilon(1e-12));
  // A dashpot that alone would pass the limit at first touch: the total is capped and the
  // elastic force stored is the capped total, never more.
  Drive h;
  h.gt = 10.0 * kL; // 10 N per m/s
  h.move(1e-6, 1);  // 1 m/s for one step of 1 us
  CHECK(std::fabs(h.t.back()) <= kL * (1.0 + 1e-12));
  CHECK(norm(h.fe) <= kL * (1.0 + 1e-12));
  // Unloaded: no force and no memory.
  h.limit = 0.0;
  h.move(1e-6, 1);
  CHECK(h.t.back() == 0.0);
  CHECK(norm(h.fe) == 0.0);
  CHECK(norm(h.ms) == 0.0);
}
