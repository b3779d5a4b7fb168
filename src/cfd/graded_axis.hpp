// Face coordinates of one graded grid axis: uniform, geometric or tanh stretching.
#pragma once

#include <string>
#include <vector>

namespace pstac::cfd {

enum class Grading { Uniform, Geometric, Tanh, Core };
// Where the small cells are: at the low end, the high end, or both ends (symmetric).
enum class Cluster { Low, High, Both };

struct AxisSpec {
  double lo = 0.0, hi = 1.0;
  int cells = 1;
  Grading grading = Grading::Uniform;
  // Geometric: ratio of neighbouring cell widths (> 1: cells grow away from the cluster end).
  // Tanh: the stretching parameter beta (> 0; larger packs the cells more tightly).
  double stretch = 1.0;
  Cluster cluster = Cluster::Both;
  // Core: `cells` uniform cells over [core_lo, core_hi], then cells growing by at most the
  // ratio `stretch` out to lo and hi (as many as that takes; the ratio is lowered a little so
  // that the last cell ends on the boundary). For a body in a large domain.
  double core_lo = 0.0, core_hi = 0.0;
};

// Increasing face coordinates (cells + 1 of them, or more for a core grading), the first lo and the
// last hi exactly. Throws InputError (prefixed by `where`) for a spec that cannot be graded.
std::vector<double> face_coordinates(const AxisSpec& spec, const std::string& where);

Grading grading_from_name(const std::string& name);
Cluster cluster_from_name(const std::string& name);

} // namespace pstac::cfd
