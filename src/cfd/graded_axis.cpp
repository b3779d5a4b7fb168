#include "cfd/graded_axis.hpp"

#include "core/error.hpp"

#include <cmath>

namespace pstac::cfd {

namespace {

// Mapping of the unit interval onto itself, xi -> s(xi), s(0) = 0, s(1) = 1, increasing.
double geometric_low(double xi, int n, double r) {
  // Cell k has width w r^k: the face after k cells is at (r^k - 1) / (r^n - 1).
  if (std::fabs(r - 1.0) < 1e-12) return xi;
  return (std::pow(r, xi * n) - 1.0) / (std::pow(r, n) - 1.0);
}

double tanh_low(double xi, double beta) {
  return 1.0 + std::tanh(beta * (xi - 1.0)) / std::tanh(beta);
}

double unit_map(const AxisSpec& s, double xi) {
  const int n = s.cells;
  switch (s.grading) {
  case Grading::Uniform:
    return xi;
  case Grading::Geometric:
    switch (s.cluster) {
    case Cluster::Low:
      return geometric_low(xi, n, s.stretch);
    case Cluster::High:
      return 1.0 - geometric_low(1.0 - xi, n, s.stretch);
    case Cluster::Both: {
      // Two mirrored halves; an odd count puts the middle cell across the centre.
      const double half = 0.5 * n;
      if (xi <= 0.5) return 0.5 * geometric_low(xi * n / half, static_cast<int>(half), s.stretch);
      return 1.0 - 0.5 * geometric_low((1.0 - xi) * n / half, static_cast<int>(half), s.stretch);
    }
    }
    break;
  case Grading::Core: // laid out by core_faces
    return xi;
  case Grading::Tanh:
    switch (s.cluster) {
    case Cluster::Low:
      return tanh_low(xi, s.stretch);
    case Cluster::High:
      return 1.0 - tanh_low(1.0 - xi, s.stretch);
    case Cluster::Both:
      return 0.5 * (1.0 + std::tanh(s.stretch * (2.0 * xi - 1.0)) / std::tanh(s.stretch));
    }
    break;
  }
  return xi;
}

// Widths h r^1 .. h r^n (n as few as reach `distance` at ratio r_max, r then lowered so
// that they sum to it exactly), nearest the core first.
std::vector<double> growing_widths(double h, double r_max, double distance) {
  std::vector<double> w;
  if (distance <= 1e-12 * h) return w;
  int n = 0;
  for (double sum = 0.0, step = h; sum < distance * (1.0 - 1e-12); ++n) {
    step *= r_max;
    sum += step;
    if (n > 100000) break;
  }
  auto total = [&](double r) {
    double sum = 0.0, step = h;
    for (int k = 0; k < n; ++k) sum += (step *= r);
    return sum;
  };
  double lo = 1e-3, hi = r_max;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (total(mid) < distance ? lo : hi) = mid;
  }
  double step = h;
  for (int k = 0; k < n; ++k) w.push_back(step *= hi);
  return w;
}

std::vector<double> core_faces(const AxisSpec& s, const std::string& where) {
  if (!(s.core_lo >= s.lo && s.core_hi <= s.hi && s.core_hi > s.core_lo))
    throw InputError(where + ": the uniform core must lie inside the axis and be longer than 0");
  if (!(s.stretch >= 1.0))
    throw InputError(where + ": a core grading needs a growth ratio stretch >= 1");
  const double h = (s.core_hi - s.core_lo) / s.cells;
  const std::vector<double> below = growing_widths(h, s.stretch, s.core_lo - s.lo);
  const std::vector<double> above = growing_widths(h, s.stretch, s.hi - s.core_hi);
  std::vector<double> f{s.lo};
  for (auto it = below.rbegin(); it != below.rend(); ++it) f.push_back(f.back() + *it);
  f.back() = s.core_lo;
  for (int i = 1; i <= s.cells; ++i) f.push_back(s.core_lo + (s.core_hi - s.core_lo) * i / s.cells);
  for (double w : above) f.push_back(f.back() + w);
  f.back() = s.hi;
  return f;
}

} // namespace

std::vector<double> face_coordinates(const AxisSpec& s, const std::string& where) {
  if (s.cells < 1) throw InputError(where + ": needs at least one cell");
  if (!(s.hi > s.lo)) throw InputError(where + ": the upper bound must exceed the lower one");
  if (s.grading == Grading::Geometric && !(s.stretch > 0.0))
    throw InputError(where + ": a geometric grading needs a ratio > 0");
  if (s.grading == Grading::Tanh && !(s.stretch > 0.0))
    throw InputError(where + ": a tanh grading needs a stretching parameter > 0");
  if (s.grading == Grading::Geometric && s.cluster == Cluster::Both && s.cells % 2 != 0)
    throw InputError(where + ": a geometric grading clustered at both ends needs an even number "
                             "of cells (two mirrored halves)");
  std::vector<double> f(s.cells + 1);
  if (s.grading == Grading::Core) {
    f = core_faces(s, where);
  } else {
    const double L = s.hi - s.lo;
    for (int i = 0; i <= s.cells; ++i)
      f[i] = s.lo + L * unit_map(s, static_cast<double>(i) / s.cells);
    f.front() = s.lo;
    f.back() = s.hi;
  }
  for (std::size_t i = 0; i + 1 < f.size(); ++i)
    if (!(f[i + 1] > f[i]))
      throw InputError(where + ": the grading collapses cell " + std::to_string(i) +
                       " (stretch too strong for the cell count)");
  return f;
}

Grading grading_from_name(const std::string& name) {
  if (name == "geometric") return Grading::Geometric;
  if (name == "tanh") return Grading::Tanh;
  if (name == "core") return Grading::Core;
  return Grading::Uniform;
}

Cluster cluster_from_name(const std::string& name) {
  if (name == "low") return Cluster::Low;
  if (name == "high") return Cluster::High;
  return Cluster::Both;
}

} // namespace pstac::cfd
