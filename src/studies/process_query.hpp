// Operator queries on a surrogate's process map: limits on outputs ("layer_roughness < 4e-5"),
// the probability that all of them hold, the point that maximises one output where they hold
// (the thesis' hybrid map, fig. 8.19, turned into an answer), and the next design points where
// the map's verdict is least certain (active learning).
#pragma once

#include "studies/surrogate_model.hpp"

#include <string>
#include <vector>

namespace pstac::studies {

struct OutputLimit {
  std::size_t output = 0; // column of the model's outputs
  bool below = true;      // output < value (else output > value)
  double value = 0.0;     // in the model's units
};

// "name < value, name > value, ..."; throws InputError naming `where` for an unknown output or
// a malformed item.
std::vector<OutputLimit> parse_limits(const std::string& text,
                                      const std::vector<std::string>& outputs,
                                      const std::string& where);

// Per row: the probability that every limit holds, the outputs taken as independent normals
// (mean, sd); where sd is NaN or zero (a network), 1 or 0 by the mean alone.
Eigen::VectorXd probability_within(const Eigen::MatrixXd& mean, const Eigen::MatrixXd& sd,
                                   const std::vector<OutputLimit>& limits);

// The row with the largest `maximise` output among those whose probability is at least
// `confidence`; -1 if there is none.
long best_row(const Eigen::MatrixXd& mean, const Eigen::VectorXd& probability, std::size_t maximise,
              double confidence);

// `count` rows of the candidates (inputs, the model's units) to run next: each step takes the
// row whose verdict is least certain (probability nearest 1/2; without limits, the largest sd
// in units of each output's range), then conditions the model on that row at its predicted
// mean (the "kriging believer"), which shrinks the uncertainty around it, so the next pick goes
// elsewhere. Needs a model with uncertainty.
std::vector<long> propose_rows(const SurrogateModel& model, const Eigen::MatrixXd& candidates,
                               const std::vector<OutputLimit>& limits, long count);

} // namespace pstac::studies
