// The models a diagnosis compares: the avatar with refitted parameters, optionally extended by
// one catalogue candidate at a strength; and the evaluator that runs them at measured points.
#pragma once

#include "studies/binding.hpp"
#include "studies/run_farm.hpp"

#include <optional>
#include <string>
#include <vector>

namespace pstac::studies {

// A fitted quantity: an avatar parameter, or a candidate's strength. Values are SI.
struct FitParam {
  std::string key;       // config key it sets
  double lo = 0, hi = 1; // range of the value (of the strength, when inverse)
  bool inverse = false;  // the key gets 1/value (e.g. compliance = 1/kt_ratio)
  std::string override_for(double value) const;
  double from_unit(double u) const { return lo + u * (hi - lo); }
  double to_unit(double v) const { return hi > lo ? (v - lo) / (hi - lo) : 0.0; }
};

// A catalogue entry ([candidate.NAME]): switches that turn the extension on, and optionally a
// strength whose value `nesting` gives back the avatar exactly (there the switches are not
// applied at all, so nesting is exact by construction).
struct Candidate {
  std::string name, help;
  std::vector<std::string> switches; // "section.key=value"
  bool has_strength = false;
  FitParam strength;
  std::vector<std::string> also_keys; // further keys set to the strength's value (both pairs)
  double nesting = 0.0;
  // Overrides at strength s (none at the nesting value).
  std::vector<std::string> overrides(double s) const;
};

struct Model {
  std::vector<double> phi;         // avatar parameters, SI
  const Candidate* cand = nullptr; // none: the avatar
  double strength = 0.0;
};

// One measured value: data set, row, compared column.
struct Point {
  int ds = 0;
  std::size_t row = 0;
  int cmp = 0;
  double y = 0, sigma = 0;
  bool held_out = false;
};

// The simulated value at a point: replicate mean and its standard error.
struct Prediction {
  double mean = 0, se = 0;
};

class Evaluator {
public:
  Evaluator(const std::vector<BoundData>& data, const std::vector<FitParam>& phi, RunFarm& farm)
      : data_(data), phi_(phi), farm_(farm) {}

  // Predictions of each model at the points; nullopt for a model whose runs failed or gave
  // no value at a point (the message says which).
  std::vector<std::optional<std::vector<Prediction>>> predict(const std::vector<Model>& models,
                                                              const std::vector<Point>& pts);
  // Standardised residuals (y - mean) / sqrt(sigma^2 + se^2).
  static std::vector<double> residuals(const std::vector<Prediction>& p,
                                       const std::vector<Point>& pts);
  // Replicate means of `outputs` of each model at each set of condition overrides of data set
  // `ds` (for probing new conditions), all in one farm call: result[condition][model],
  // nullopt where a run failed.
  std::vector<std::vector<std::optional<std::vector<double>>>>
  predict_at(const std::vector<Model>& models, int ds,
             const std::vector<std::vector<std::string>>& conditions,
             const std::vector<std::string>& outputs);
  const std::string& last_failure() const { return failure_; }

private:
  std::vector<std::string> model_overrides(const Model& m) const;
  const std::vector<BoundData>& data_;
  const std::vector<FitParam>& phi_;
  RunFarm& farm_;
  std::string failure_;
};

} // namespace pstac::studies
