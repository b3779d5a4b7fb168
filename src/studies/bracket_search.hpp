// Root finding on a noisy, monotone response: bracketing with replicate means (calibration).
#pragma once

#include <functional>
#include <string>
#include <utility>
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

// Two targets on two responses that both rise with x (the VE1 angle and the VE2 ceiling, i.e.
// VE2 at the top of its mu_pv bracket, against mu_pp), when the first target fixes x only to
// within its tolerance band [xa, xb] and the second response at xa misses its target from
// below: each step aims response 1 at the point where both misfits are equal,
//   r1 = (t1 + t2 + (r1 - r2 at xa)) / 2,
// by interpolating r1 linearly between xa (r1 = a1) and xb (r1 = b1), evaluates both responses
// there and ends when both are within the tolerance; otherwise the new point replaces xa (both
// low) or xb (either above). Stops after `steps` steps or when the band is narrower than
// x_resolution.
struct CoupledStep {
  double x = 0.0;
  Evaluation r1, r2;
  double aim = 0.0; // response 1 aimed at
};
struct CoupledResult {
  bool converged = false;
  std::vector<CoupledStep> steps;
  std::string message;
};
CoupledResult
coupled_band_search(double t1, double t2, double tolerance, double x_resolution, int steps,
                    double xa, Evaluation a1, Evaluation a2, double xb, double b1,
                    const std::function<std::pair<Evaluation, Evaluation>(double x)>& evaluate);

// Mean and standard error of the mean of replicate values.
Evaluation summarize(double x, std::vector<double> replicates);

} // namespace pstac::studies
