#include "core/error.hpp"
#include "mesh/height_map.hpp"
#include "mesh/height_probe.hpp"
#include "pstac_catch.hpp"
#include "scratch_dir.hpp"

#include <cmath>
#include <fstream>

using namespace pstac;
using mesh::HeightMap;
using mesh::TriMesh;

namespace {

mesh::RoughSurfaceSpec strip(double sq, double l, std::uint64_t seed = 1) {
  mesh::RoughSurfaceSpec s;
  s.x0 = 0.0;
  s.x1 = 20e-3;
  s.y0 = 0.0;
  s.y1 = 10e-3;
  s.spacing = 50e-6;
  s.sq = sq;
  s.correlation_length = l;
  s.seed = seed;
  return s;
}

// Mean over the map of (z(x) - mean)(z(x + lag) - mean) / Sq², lag along x in nodes.
double autocorrelation_x(const HeightMap& m, int lag) {
  const double mean = mesh::mean_height(m), sq = mesh::rms_roughness(m);
  double s = 0.0;
  long n = 0;
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i + lag < m.nx; ++i, ++n)
      s += (m.node(i, j) - mean) * (m.node(i + lag, j) - mean);
  return s / n / (sq * sq);
}

} // namespace

TEST_CASE("rough surface: Sq as asked, normal heights, Gaussian correlation of the asked "
          "length",
          "[mesh][substrate]") {
  const double sq = 46e-6, l = 0.5e-3;
  const HeightMap m = mesh::rough_height_map(strip(sq, l));
  CHECK(mesh::rms_roughness(m) == Approx(sq).epsilon(1e-12));
  CHECK(mesh::mean_height(m) == Approx(0.0).margin(1e-12 * sq));
  // Skewness and kurtosis of a normal distribution: 0 and 3 (the thesis' real printed part:
  // 0.15 and 3.34). Over 20 × 10 correlation areas the sample values scatter by about 0.1.
  double m3 = 0.0, m4 = 0.0;
  for (double z : m.z) {
    m3 += std::pow(z / sq, 3) / m.z.size();
    m4 += std::pow(z / sq, 4) / m.z.size();
  }
  CHECK(std::fabs(m3) < 0.3);
  CHECK(m4 == Approx(3.0).margin(0.5));
  // exp(-r²/l²): e^-1 at r = l, e^-1/4 at l/2.
  const int lag = static_cast<int>(std::lround(l / m.dx));
  CHECK(autocorrelation_x(m, lag) == Approx(std::exp(-1.0)).margin(0.1));
  CHECK(autocorrelation_x(m, lag / 2) == Approx(std::exp(-0.25)).margin(0.1));
  CHECK(autocorrelation_x(m, 4 * lag) == Approx(0.0).margin(0.1));
}

TEST_CASE("rough surface: reproducible from its seed, periodic across y, tracks along x",
          "[mesh][substrate]") {
  const HeightMap a = mesh::rough_height_map(strip(99e-6, 0.3e-3, 5));
  const HeightMap b = mesh::rough_height_map(strip(99e-6, 0.3e-3, 5));
  const HeightMap c = mesh::rough_height_map(strip(99e-6, 0.3e-3, 6));
  CHECK(a.z == b.z);
  CHECK(a.z != c.z);
  // Node ny is node 0: the last row's neighbour across the period is the first row, and the
  // step between them is no larger than a step inside the map.
  double inner = 0.0, across = 0.0;
  for (int i = 0; i < a.nx; ++i) {
    inner = std::max(inner, std::fabs(a.node(i, 1) - a.node(i, 0)));
    across = std::max(across, std::fabs(a.node(i, a.ny) - a.node(i, a.ny - 1)));
  }
  CHECK(a.node(3, a.ny) == a.node(3, 0));
  CHECK(across < 2.0 * inner);

  mesh::RoughSurfaceSpec s = strip(46e-6, 0.5e-3);
  s.striation_wavelength = 1e-3;
  s.striation_fraction = 0.6;
  const HeightMap t = mesh::rough_height_map(s);
  CHECK(mesh::rms_roughness(t) == Approx(46e-6).epsilon(1e-12));
  // Averaged along x (the track direction) the random part mostly cancels and the tracks'
  // cosine of period 1 mm across y remains, with about 60 % of the variance.
  std::vector<double> row(t.ny, 0.0);
  for (int j = 0; j < t.ny; ++j)
    for (int i = 0; i < t.nx; ++i) row[j] += t.node(i, j) / t.nx;
  double proj = 0.0;
  for (int j = 0; j < t.ny; ++j) proj += row[j] * std::cos(2 * M_PI * j * t.dy / 1e-3) * 2 / t.ny;
  const double amplitude = 46e-6 * std::sqrt(2 * 0.6);
  CHECK(proj == Approx(amplitude).epsilon(0.05));
}

TEST_CASE("substrate mesh: the profilometer reads the generated Sq back from the triangles",
          "[mesh][substrate]") {
  const HeightMap m = mesh::rough_height_map(strip(46e-6, 0.5e-3));
  const TriMesh mesh = mesh::height_map_mesh(m, 1e-3);
  CHECK(mesh.topology_warnings().size() == 1); // an open sheet: only its border
  // Probe points between the nodes (a different set than the nodes themselves).
  const dem::ProfileGrid g = dem::ProfileGrid::covering(1e-3, 19e-3, 0.0, 10e-3, 37e-6);
  const std::vector<double> h = mesh::surface_heights(mesh, g);
  double mean = 0.0, s2 = 0.0;
  for (double z : h) {
    REQUIRE(!std::isnan(z));
    mean += z / h.size();
  }
  for (double z : h) s2 += (z - mean) * (z - mean) / h.size();
  // Linear interpolation between nodes 10 per correlation length apart loses about 1 %.
  CHECK(std::sqrt(s2) == Approx(46e-6).epsilon(0.03));
  // Across the periodic edge the margin repeats the first rows.
  const dem::ProfileGrid edge = dem::ProfileGrid::covering(5e-3, 5.1e-3, 10e-3, 10.4e-3, 25e-6);
  const dem::ProfileGrid start = dem::ProfileGrid::covering(5e-3, 5.1e-3, 0.0, 0.4e-3, 25e-6);
  const std::vector<double> he = mesh::surface_heights(mesh, edge);
  const std::vector<double> hs = mesh::surface_heights(mesh, start);
  for (std::size_t k = 0; k < he.size(); ++k) CHECK(he[k] == Approx(hs[k]).margin(1e-12));
}

TEST_CASE("substrate mesh: a missing triangle is a hole the profilometer reports",
          "[mesh][substrate]") {
  const HeightMap m = mesh::flat_height_map(0.0, 1e-3, 0.0, 1e-3, 0.0);
  TriMesh whole = mesh::height_map_mesh(m, 0.0);
  std::vector<mesh::Tri> tris = whole.triangles();
  tris.pop_back();
  const TriMesh holed(whole.vertices(), tris);
  const dem::ProfileGrid g = dem::ProfileGrid::covering(0.0, 1e-3, 0.0, 1e-3, 1e-4);
  int holes = 0;
  for (double z : mesh::surface_heights(holed, g)) holes += std::isnan(z) ? 1 : 0;
  CHECK(holes == 45); // half of the 10 × 10 points, less the 5 on the diagonal kept by both
  for (double z : mesh::surface_heights(whole, g)) CHECK(z == 0.0);
}

TEST_CASE("height map CSV: read on its grid; holes and strays are errors with file and line",
          "[mesh][substrate]") {
  const auto dir = scratch_dir("mesh", "height_map_csv");
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::string good = write("good.csv", "# x, y, z in mm\n0,0,0.01\n1,0,0.02\n0,1,0.03\n"
                                             "1,1,0.04\n0,2,0.05\n1,2,0.06\n");
  const HeightMap m = mesh::read_height_map_csv(good, 1e-3);
  CHECK(m.nx == 2);
  CHECK(m.ny == 3);
  CHECK(m.dx == Approx(1e-3));
  CHECK(m.node(1, 2) == Approx(0.06e-3));
  CHECK(m.period_y() == Approx(3e-3));
  const std::string hole = write("hole.csv", "0,0,0\n1,0,0\n0,1,0\n1,1,0\n0,2,0\n");
  CHECK_THROWS_WITH(mesh::read_height_map_csv(hole),
                    Catch::Contains("hole.csv") && Catch::Contains("hole in the grid"));
  const std::string stray = write("stray.csv", "0,0,0\n1,0,0\n0,1,0\n1,1,0\n0.5,0.3,0\n");
  CHECK_THROWS_WITH(mesh::read_height_map_csv(stray),
                    Catch::Contains("stray.csv:5") && Catch::Contains("off the regular grid"));
}

TEST_CASE("substrate mesh: a dosing pit is cut out, its walls face into it and share the rim",
          "[mesh][substrate]") {
  mesh::RoughSurfaceSpec s = strip(46e-6, 0.5e-3);
  s.x1 = 10e-3;
  s.y1 = 2e-3;
  s.spacing = 0.25e-3;
  const HeightMap m = mesh::rough_height_map(s);
  mesh::HeightMapPit pit{8, 16, -3e-3}; // x = 2..4 mm
  const TriMesh t = mesh::height_map_mesh(m, 0.0, &pit);
  const TriMesh full = mesh::height_map_mesh(m, 0.0);
  // The pit's 8 × 8 cells are gone and two walls of 8 rows of two triangles came in.
  CHECK(t.num_triangles() == full.num_triangles() - 2 * 8 * m.ny + 2 * 2 * m.ny);
  // Walls reuse the rim's surface nodes: only the bottom rows are new vertices.
  CHECK(t.num_vertices() == full.num_vertices() + 2 * (m.ny + 1));
  int wall0 = 0, wall1 = 0;
  for (int k = 0; k < t.num_triangles(); ++k) {
    const Vec3 n = t.face_normal(k);
    if (n.x > 0.99) ++wall0; // at x = 2 mm, facing +x into the pit
    if (n.x < -0.99) ++wall1;
  }
  CHECK(wall0 == 2 * m.ny);
  CHECK(wall1 == 2 * m.ny);
  // Every rim edge joins a surface cell and a wall: no open edge along the rim.
  const dem::ProfileGrid g = dem::ProfileGrid::covering(0.0, 10e-3, 0.0, 2e-3, 0.1e-3);
  const std::vector<double> h = mesh::surface_heights(t, g);
  for (int i = 0; i < g.nx; ++i) {
    const bool inside = g.x(i) > 2e-3 && g.x(i) < 4e-3;
    CHECK(std::isnan(h[i]) == inside);
  }
  mesh::HeightMapPit deep{8, 16, 1.0}; // a bottom above the surface
  CHECK_THROWS_AS(mesh::height_map_mesh(m, 0.0, &deep), InputError);
  mesh::HeightMapPit edge{0, 4, -3e-3}; // no surface on one side
  CHECK_THROWS_AS(mesh::height_map_mesh(m, 0.0, &edge), InputError);
}
