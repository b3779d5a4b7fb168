// Face coordinates of one graded grid axis: uniform, geometric or tanh stretching.
#pragma once

#include <string>
#include <vector>

namespace pstac::cfd {

enum class Grading { Uniform, Geometric, Tanh };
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
};

// cells + 1 increasing face coordinates, the first lo and the last hi exactly. Throws
// InputError (prefixed by `where`) for a spec that cannot be graded.
std::vector<double> face_coordinates(const AxisSpec& spec, const std::string& where);

Grading grading_from_name(const std::string& name);
Cluster cluster_from_name(const std::string& name);

} // namespace pstac::cfd
