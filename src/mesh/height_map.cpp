#include "mesh/height_map.hpp"

#include "core/error.hpp"
#include "io/csv_read.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <map>
#include <random>
#include <string>

namespace pstac::mesh {

double HeightMap::node(int i, int j) const {
  j %= ny;
  if (j < 0) j += ny;
  return z[static_cast<std::size_t>(j) * nx + i];
}

double HeightMap::at(double x, double y) const {
  const double fx = std::clamp((x - x0) / dx, 0.0, static_cast<double>(nx - 1));
  const double fy = (y - y0) / dy;
  const int i = std::min(static_cast<int>(fx), nx - 2);
  const int j = static_cast<int>(std::floor(fy));
  const double u = fx - i, v = fy - j;
  return (1 - u) * (1 - v) * node(i, j) + u * (1 - v) * node(i + 1, j) +
         (1 - u) * v * node(i, j + 1) + u * v * node(i + 1, j + 1);
}

namespace {

int whole_cells(double length, double spacing) {
  return std::max(1, static_cast<int>(std::lround(length / spacing)));
}

// A uniform number in [0, 1) from the generator's raw bits, the same on every platform
// (library distributions are not specified bit for bit).
double unit_uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Shifts the nodes to mean zero and scales them to RMS `sq` (a flat field stays flat).
void normalise(HeightMap& m, double sq) {
  const double mean = mean_height(m), rms = rms_roughness(m);
  for (double& h : m.z) h = rms > 0.0 ? (h - mean) * (sq / rms) : 0.0;
}

} // namespace

HeightMap rough_height_map(const RoughSurfaceSpec& s) {
  if (!(s.x1 > s.x0) || !(s.y1 > s.y0))
    throw InputError("rough surface: needs x1 > x0 and y1 > y0");
  if (!(s.spacing > 0.0) || !(s.sq >= 0.0) || !(s.correlation_length > 0.0))
    throw InputError("rough surface: needs spacing > 0, sq >= 0 and correlation_length > 0");
  if (!(s.striation_fraction >= 0.0 && s.striation_fraction <= 1.0))
    throw InputError("rough surface: striation_fraction must lie in [0, 1]");
  HeightMap m;
  const int cx = whole_cells(s.x1 - s.x0, s.spacing);
  m.ny = whole_cells(s.y1 - s.y0, s.spacing);
  m.nx = cx + 1;
  m.x0 = s.x0;
  m.y0 = s.y0;
  m.dx = (s.x1 - s.x0) / cx;
  m.dy = (s.y1 - s.y0) / m.ny;
  if (static_cast<double>(m.nx) * m.ny > 5e7)
    throw InputError("rough surface: more than 5e7 nodes; use a coarser spacing");
  m.z.assign(static_cast<std::size_t>(m.nx) * m.ny, 0.0);

  // Modes k = (2π p / Lx, 2π q / Ly) with the Gaussian spectrum exp(-k² l² / 4) of the
  // autocorrelation exp(-r² / l²), up to where it has fallen to exp(-9) or to the grid's
  // Nyquist limit. The field is periodic over Lx = cx dx + dx: one cell longer than the map,
  // so its last node does not repeat the first.
  const double lx = (cx + 1) * m.dx, ly = m.period_y(), l = s.correlation_length;
  const double kmax = std::min(6.0 / l, M_PI / std::min(m.dx, m.dy));
  const int P = static_cast<int>(kmax * lx / (2 * M_PI)),
            Q = static_cast<int>(kmax * ly / (2 * M_PI));
  std::mt19937_64 rng(s.seed);
  const int nq = 2 * Q + 1;
  std::vector<std::complex<double>> c(static_cast<std::size_t>(P + 1) * nq);
  for (int p = 0; p <= P; ++p)
    for (int q = -Q; q <= Q; ++q) {
      const double phase = 2 * M_PI * unit_uniform(rng); // drawn for every mode: fixed stream
      if (p == 0 && q <= 0) continue; // half plane: (p, q) and (-p, -q) are one real mode
      const double kx = 2 * M_PI * p / lx, ky = 2 * M_PI * q / ly;
      const double k2 = kx * kx + ky * ky;
      if (k2 > kmax * kmax) continue;
      c[static_cast<std::size_t>(p) * nq + (q + Q)] = std::polar(std::exp(-k2 * l * l / 8), phase);
    }
  if (s.striation_fraction < 1.0 && s.sq > 0.0) {
    // z = Re Σ_p e^{i kx x} B_p(y) with B_p(y) = Σ_q c_pq e^{i ky y}: rows first, then nodes.
    std::vector<std::complex<double>> B(static_cast<std::size_t>(P + 1));
    for (int j = 0; j < m.ny; ++j) {
      const double y = j * m.dy;
      for (int p = 0; p <= P; ++p) {
        std::complex<double> b = 0.0;
        for (int q = -Q; q <= Q; ++q)
          b += c[static_cast<std::size_t>(p) * nq + (q + Q)] *
               std::polar(1.0, 2 * M_PI * q * y / ly);
        B[p] = b;
      }
      for (int i = 0; i < m.nx; ++i) {
        const double x = i * m.dx;
        std::complex<double> h = 0.0;
        for (int p = 0; p <= P; ++p) h += B[p] * std::polar(1.0, 2 * M_PI * p * x / lx);
        m.z[static_cast<std::size_t>(j) * m.nx + i] = h.real();
      }
    }
    normalise(m, std::sqrt(1.0 - s.striation_fraction));
  }
  if (s.striation_fraction > 0.0) {
    if (!(s.striation_wavelength > 0.0))
      throw InputError("rough surface: striation_fraction > 0 needs striation_wavelength > 0");
    const int tracks = whole_cells(ly, s.striation_wavelength);
    const double a = std::sqrt(2.0 * s.striation_fraction); // cos² averages to 1/2
    for (int j = 0; j < m.ny; ++j)
      for (int i = 0; i < m.nx; ++i)
        m.z[static_cast<std::size_t>(j) * m.nx + i] += a * std::cos(2 * M_PI * tracks * j / m.ny);
  }
  normalise(m, s.sq);
  return m;
}

HeightMap flat_height_map(double x0, double x1, double y0, double y1, double z) {
  if (!(x1 > x0) || !(y1 > y0)) throw InputError("flat substrate: needs x1 > x0 and y1 > y0");
  HeightMap m;
  m.x0 = x0;
  m.y0 = y0;
  m.nx = 2;
  m.ny = 1;
  m.dx = x1 - x0;
  m.dy = y1 - y0;
  m.z = {z, z};
  return m;
}

HeightMap read_height_map_csv(const std::filesystem::path& path, double unit) {
  io::CsvReadOptions opt;
  opt.finite_only = true;
  const io::NumericData data = io::read_numeric_file(path, opt);
  const std::string file = path.string();
  std::vector<std::array<double, 3>> pts;
  std::vector<std::size_t> lines;
  for (const auto& b : data.blocks)
    for (std::size_t r = 0; r < b.rows.size(); ++r) {
      if (b.rows[r].size() != 3)
        throw InputError(file + ":" + std::to_string(b.first_line + r) +
                         ": a height map row needs 3 values (x, y, z)");
      pts.push_back({b.rows[r][0] * unit, b.rows[r][1] * unit, b.rows[r][2] * unit});
      lines.push_back(b.first_line + r);
    }
  if (pts.size() < 4) throw InputError(file + ": a height map needs at least 2 × 2 nodes");
  // The distinct x and y values, merged within a millionth of the smallest step.
  auto axis = [&](int c) {
    std::vector<double> v;
    for (const auto& p : pts) v.push_back(p[c]);
    std::sort(v.begin(), v.end());
    const double tol = 1e-9 * std::max(1e-30, v.back() - v.front());
    v.erase(std::unique(v.begin(), v.end(), [&](double a, double b) { return b - a <= tol; }),
            v.end());
    return v;
  };
  const std::vector<double> xs = axis(0), ys = axis(1);
  if (xs.size() < 2 || ys.size() < 2)
    throw InputError(file + ": a height map needs at least 2 distinct x and 2 distinct y values");
  HeightMap m;
  m.nx = static_cast<int>(xs.size());
  m.ny = static_cast<int>(ys.size());
  m.x0 = xs.front();
  m.y0 = ys.front();
  m.dx = (xs.back() - xs.front()) / (m.nx - 1);
  m.dy = (ys.back() - ys.front()) / (m.ny - 1);
  auto index = [&](double v, double v0, double d, int n, std::size_t line, const char* what) {
    const double f = (v - v0) / d;
    const long k = std::lround(f);
    if (std::fabs(f - k) > 1e-6 || k < 0 || k >= n)
      throw InputError(file + ":" + std::to_string(line) + ": " + what +
                       " is off the regular grid of the height map (spacing " + std::to_string(d) +
                       " m)");
    return static_cast<int>(k);
  };
  std::vector<char> seen(static_cast<std::size_t>(m.nx) * m.ny, 0);
  m.z.assign(seen.size(), 0.0);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const int i = index(pts[k][0], m.x0, m.dx, m.nx, lines[k], "x");
    const int j = index(pts[k][1], m.y0, m.dy, m.ny, lines[k], "y");
    const std::size_t at = static_cast<std::size_t>(j) * m.nx + i;
    if (seen[at])
      throw InputError(file + ":" + std::to_string(lines[k]) + ": node (x, y) given twice");
    seen[at] = 1;
    m.z[at] = pts[k][2];
  }
  for (int j = 0; j < m.ny; ++j)
    for (int i = 0; i < m.nx; ++i)
      if (!seen[static_cast<std::size_t>(j) * m.nx + i])
        throw InputError(file +
                         ": the height map has no node at x = " + std::to_string(m.x0 + i * m.dx) +
                         ", y = " + std::to_string(m.y0 + j * m.dy) + " (m): a hole in the grid");
  return m;
}

double mean_height(const HeightMap& m) {
  double s = 0.0;
  for (double h : m.z) s += h;
  return m.z.empty() ? 0.0 : s / static_cast<double>(m.z.size());
}

double rms_roughness(const HeightMap& m) {
  const double mean = mean_height(m);
  double s = 0.0;
  for (double h : m.z) s += (h - mean) * (h - mean);
  return m.z.empty() ? 0.0 : std::sqrt(s / static_cast<double>(m.z.size()));
}

TriMesh height_map_mesh(const HeightMap& m, double y_margin, const HeightMapPit* pit) {
  if (m.nx < 2 || m.ny < 1) throw InputError("height map mesh: needs at least 2 × 1 nodes");
  if (pit && !(pit->i0 > 0 && pit->i0 < pit->i1 && pit->i1 < m.nx - 1))
    throw InputError("height map mesh: the pit must lie inside the surface, with surface on "
                     "both sides of it");
  const int extra = y_margin > 0.0 ? static_cast<int>(std::ceil(y_margin / m.dy)) : 0;
  const int j0 = -extra, j1 = m.ny + extra; // rows j0 .. j1 inclusive
  std::vector<Vec3> v;
  for (int j = j0; j <= j1; ++j)
    for (int i = 0; i < m.nx; ++i) v.push_back({m.x0 + i * m.dx, m.y0 + j * m.dy, m.node(i, j)});
  auto id = [&](int i, int j) { return (j - j0) * m.nx + i; };
  std::vector<Tri> tris;
  for (int j = j0; j < j1; ++j)
    for (int i = 0; i + 1 < m.nx; ++i) {
      if (pit && i >= pit->i0 && i < pit->i1) continue;
      tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  if (pit) {
    // Each wall: the surface's nodes of its column on top, a row of new nodes at the bottom.
    for (int side = 0; side < 2; ++side) {
      const int i = side == 0 ? pit->i0 : pit->i1;
      const int b0 = static_cast<int>(v.size());
      for (int j = j0; j <= j1; ++j) v.push_back({m.x0 + i * m.dx, m.y0 + j * m.dy, pit->bottom_z});
      auto bot = [&](int j) { return b0 + (j - j0); };
      for (int j = j0; j < j1; ++j) {
        if (m.node(i, j) <= pit->bottom_z || m.node(i, j + 1) <= pit->bottom_z)
          throw InputError("height map mesh: the pit's bottom is above the surface");
        if (side == 0) { // at i0 the pit lies towards +x: normal +x
          tris.push_back({id(i, j), bot(j), bot(j + 1)});
          tris.push_back({id(i, j), bot(j + 1), id(i, j + 1)});
        } else {
          tris.push_back({id(i, j), bot(j + 1), bot(j)});
          tris.push_back({id(i, j), id(i, j + 1), bot(j + 1)});
        }
      }
    }
  }
  return TriMesh(std::move(v), std::move(tris));
}

} // namespace pstac::mesh
