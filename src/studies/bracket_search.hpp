// Root finding on a noisy, monotone response: bracketing with replicate means (calibration).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace pstac::studies {

// One evaluation of the response at a parameter value: the mean of its replicates.
struct Evaluation {
  double x = 0.0;
  double mean = 0.0;
  double stderr_mean = 0.0; // standard error of the mean over replicates (0 for one)
  std::vector<double> replicates;
};

struct SearchSettings {
  double lo = 0.0, hi = 1.0; // bracket of the parameter
  double target = 0.0;
  double tolerance = 0.0;    // |mean - target| <= tolerance ends the search
  double x_resolution = 0.0; // a bracket narrower than this ends it too (not converged)
  int max_evaluations = 10;  // including the two ends
};

struct SearchResult {
  bool converged = false;
  double x = 0.0; // best parameter found (closest mean to the target)
  Evaluation best;
  std::vector<Evaluation> history; // in the order evaluated
  std::string message;             // why it stopped
};

// `evaluate(x)` runs the replicates at x and returns their mean; the response is assumed to
// rise or fall monotonically with x, but each evaluation is noisy. The ends are evaluated
// first; if the target is not between their means the search stops (not converged) and says
// so, since a root outside the bracket cannot be trusted from noisy ends. Inside, each new point
// is the secant (regula falsi) estimate from the two bracket ends, kept at least a tenth of the
// bracket away from either end so that one noisy end cannot stall the bracket; the bracket end
// on the same side of the target as the new mean is replaced, and an end kept twice in a row
// has its misfit halved in the secant (the Illinois rule), so a curved response converges
// from both sides instead of creeping in from one.
SearchResult bracket_search(const SearchSettings& s,
                            const std::function<Evaluation(double x)>& evaluate);

// Mean and standard error of the mean of replicate values.
Evaluation summarize(double x, std::vector<double> replicates);

} // namespace pstac::studies
