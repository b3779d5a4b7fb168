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
  const double L = s.hi - s.lo;
  for (int i = 0; i <= s.cells; ++i)
    f[i] = s.lo + L * unit_map(s, static_cast<double>(i) / s.cells);
  f.front() = s.lo;
  f.back() = s.hi;
  for (int i = 0; i < s.cells; ++i)
    if (!(f[i + 1] > f[i]))
      throw InputError(where + ": the grading collapses cell " + std::to_string(i) +
                       " (stretch too strong for the cell count)");
  return f;
}

Grading grading_from_name(const std::string& name) {
  if (name == "geometric") return Grading::Geometric;
  if (name == "tanh") return Grading::Tanh;
  return Grading::Uniform;
}

Cluster cluster_from_name(const std::string& name) {
  if (name == "low") return Cluster::Low;
  if (name == "high") return Cluster::High;
  return Cluster::Both;
}

} // namespace pstac::cfd
