#include "studies/process_query.hpp"

#include "core/error.hpp"
#include "studies/binding.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace pstac::studies {

std::vector<OutputLimit> parse_limits(const std::string& text,
                                      const std::vector<std::string>& outputs,
                                      const std::string& where) {
  std::vector<OutputLimit> out;
  for (const std::string& item : split_list(text)) {
    const auto op = item.find_first_of("<>");
    if (op == std::string::npos)
      throw InputError(where + ": expected 'output < value' or 'output > value', got '" + item +
                       "'");
    OutputLimit l;
    l.below = item[op] == '<';
    const std::string name = trim_text(item.substr(0, op));
    std::string value = trim_text(item.substr(op + 1));
    if (!value.empty() && value[0] == '=') value = trim_text(value.substr(1)); // <= reads as <
    const auto it = std::find(outputs.begin(), outputs.end(), name);
    if (it == outputs.end())
      throw InputError(where + ": '" + name + "' is not an output of the model");
    l.output = static_cast<std::size_t>(it - outputs.begin());
    char* end = nullptr;
    l.value = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0')
      throw InputError(where + ": '" + value + "' is not a number (the model's units, SI)");
    out.push_back(l);
  }
  return out;
}

Eigen::VectorXd probability_within(const Eigen::MatrixXd& mean, const Eigen::MatrixXd& sd,
                                   const std::vector<OutputLimit>& limits) {
  Eigen::VectorXd p = Eigen::VectorXd::Ones(mean.rows());
  for (Eigen::Index r = 0; r < mean.rows(); ++r)
    for (const OutputLimit& l : limits) {
      const auto c = static_cast<Eigen::Index>(l.output);
      const double margin = l.below ? l.value - mean(r, c) : mean(r, c) - l.value;
      const double s = sd(r, c);
      // P(output on the right side) for a normal of this mean and sd.
      p(r) *= std::isfinite(s) && s > 0.0 ? 0.5 * std::erfc(-margin / (s * std::sqrt(2.0)))
                                          : (margin > 0.0 ? 1.0 : 0.0);
    }
  return p;
}

long best_row(const Eigen::MatrixXd& mean, const Eigen::VectorXd& probability, std::size_t maximise,
              double confidence) {
  long best = -1;
  const auto c = static_cast<Eigen::Index>(maximise);
  for (Eigen::Index r = 0; r < mean.rows(); ++r)
    if (probability(r) >= confidence && (best < 0 || mean(r, c) > mean(best, c))) best = r;
  return best;
}

std::vector<long> propose_rows(const SurrogateModel& model, const Eigen::MatrixXd& candidates,
                               const std::vector<OutputLimit>& limits, long count) {
  if (!model.has_uncertainty())
    throw InputError("proposing design points needs a surrogate with an uncertainty (train with "
                     "model = gp)");
  std::vector<long> picked;
  SurrogateModel m = model;
  const Eigen::VectorXd range = model.output_scaling.hi - model.output_scaling.lo;
  for (long k = 0; k < std::min<long>(count, candidates.rows()); ++k) {
    Eigen::MatrixXd sd;
    const Eigen::MatrixXd mean = m.predict(candidates, sd);
    Eigen::VectorXd score(candidates.rows());
    if (limits.empty()) {
      for (Eigen::Index r = 0; r < sd.rows(); ++r) {
        double s = 0.0;
        for (Eigen::Index c = 0; c < sd.cols(); ++c)
          s = std::max(s, range(c) > 0.0 ? sd(r, c) / range(c) : 0.0);
        score(r) = s;
      }
    } else {
      // The chance that the verdict (inside / outside the limits) is wrong.
      const Eigen::VectorXd p = probability_within(mean, sd, limits);
      score = p.cwiseMin(Eigen::VectorXd::Ones(p.size()) - p);
    }
    for (const long r : picked) score(r) = -1.0; // never twice
    Eigen::Index best = 0;
    score.maxCoeff(&best);
    if (score(best) <= 0.0) break; // nothing uncertain is left
    picked.push_back(static_cast<long>(best));
    m = m.believing(candidates.row(best));
  }
  return picked;
}

} // namespace pstac::studies
