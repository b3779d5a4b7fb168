#include "dem/layer_metrics.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
using dem::ProfileGrid;

namespace {

// A square-packed monolayer of spheres of radius r (pitch 2r) resting on the plane z = z0,
// n × n of them filling the region [0, 2 r n]².
struct Monolayer {
  std::vector<Vec3> x;
  std::vector<double> radius, mass;
};
Monolayer monolayer(int n, double r, double z0, double density) {
  Monolayer m;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.x.push_back({(2 * i + 1) * r, (2 * j + 1) * r, z0 + r});
      m.radius.push_back(r);
      m.mass.push_back(density * 4.0 / 3.0 * M_PI * r * r * r);
    }
  return m;
}

} // namespace

// Per unit cell of side 2r the disc of radius r covers π/4 of the area; above it the surface is
// r + s with s = sqrt(r² - ρ²), whose disc means are E[s] = 2r/3 and E[s²] = r²/2. So
// h_avg - b = (π/4)(5r/3), E[(h-b)²] = (π/4)(17/6) r², and Φ = 1 - (4/3 π r³)/(4r² · 5πr/12) = 0.2.
TEST_CASE("layer metrics: a square-packed monolayer has its closed-form thk, Ms, Rq and "
          "porosity",
          "[dem][layer]") {
  const double r = 125e-6, z0 = 1e-3, rho = 4430.0, U = 0.1;
  const int n = 8;
  const Monolayer L = monolayer(n, r, z0, rho);
  const ProfileGrid g = ProfileGrid::covering(0.0, 2 * r * n, 0.0, 2 * r * n, r / 100);
  const std::vector<double> base(g.size(), z0);
  const std::vector<double> top = dem::top_surface(g, base, L.x, L.radius);
  const dem::LayerMetrics m = dem::layer_metrics(g, base, top, L.x, L.radius, L.mass, U);

  const double thk = M_PI / 4 * 5 * r / 3;
  const double rq = r * std::sqrt(M_PI / 4 * 17.0 / 6.0 - std::pow(M_PI / 4 * 5.0 / 3.0, 2));
  CHECK(m.b_avg == Approx(z0).epsilon(1e-10));
  CHECK(m.thk_avg == Approx(thk).epsilon(2e-3));
  CHECK(m.h_avg == Approx(z0 + thk).epsilon(1e-3));
  CHECK(m.particles == n * n);
  CHECK(m.mass == Approx(n * n * rho * 4.0 / 3.0 * M_PI * r * r * r).epsilon(1e-12));
  CHECK(m.roughness == Approx(rq).epsilon(5e-3));
  CHECK(m.porosity == Approx(0.2).epsilon(5e-3));
  CHECK(m.coverage == Approx(M_PI / 4).epsilon(2e-3));
  CHECK(m.throughput == Approx(U * m.thk_avg).epsilon(1e-12));
}

TEST_CASE("layer metrics: bare substrate reads as h = b, particles outside the region do "
          "not count",
          "[dem][layer]") {
  const ProfileGrid g = ProfileGrid::covering(0.0, 1e-3, 0.0, 1e-3, 1e-5);
  std::vector<double> base(g.size());
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) base[j * g.nx + i] = 1e-5 * std::sin(2 * M_PI * g.x(i) / 1e-3);
  // One sphere well outside the region in x: nothing changes.
  const std::vector<Vec3> x = {{3e-3, 0.5e-3, 2e-4}};
  const std::vector<double> r = {1e-4}, mass = {1e-8};
  const std::vector<double> top = dem::top_surface(g, base, x, r);
  CHECK(top == base);
  const dem::LayerMetrics m = dem::layer_metrics(g, base, top, x, r, mass, 0.1);
  CHECK(m.particles == 0);
  CHECK(m.mass == 0.0);
  CHECK(m.coverage == 0.0);
  CHECK(m.thk_avg == Approx(0.0).margin(1e-18));
  CHECK(std::isnan(m.porosity));
  // The roughness of the bare sine is its RMS, 1e-5 / sqrt(2).
  CHECK(m.roughness == Approx(1e-5 / std::sqrt(2.0)).epsilon(1e-3));
}

TEST_CASE("layer metrics: on a periodic strip a sphere across the edge covers both sides",
          "[dem][layer]") {
  const double w = 1e-3, r = 1e-4;
  ProfileGrid g = ProfileGrid::covering(0.0, w, 0.0, w, 1e-5, w);
  const std::vector<double> base(g.size(), 0.0);
  const std::vector<Vec3> x = {{0.5e-3, w - 0.2 * r, r}}; // near y = w, reaching over it
  const std::vector<double> rad = {r};
  const std::vector<double> top = dem::top_surface(g, base, x, rad);
  int low_side = 0;
  for (int i = 0; i < g.nx; ++i)
    if (top[i] > 0.0) ++low_side; // row j = 0, next to y = 0
  CHECK(low_side > 0);
  g.period_y = 0.0;
  const std::vector<double> open = dem::top_surface(g, base, x, rad);
  int open_low = 0;
  for (int i = 0; i < g.nx; ++i)
    if (open[i] > 0.0) ++open_low;
  CHECK(open_low == 0);
}
