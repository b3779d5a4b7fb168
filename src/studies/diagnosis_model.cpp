#include "studies/diagnosis_model.hpp"

#include "studies/misfit_stats.hpp"

#include <cmath>
#include <fmt/format.h>
#include <map>

namespace pstac::studies {

std::string FitParam::override_for(double value) const {
  const double v = inverse ? 1.0 / value : value;
  return fmt::format("{}={:.17g}", key, v);
}

std::vector<std::string> Candidate::overrides(double s) const {
  if (has_strength && s == nesting) return {};
  std::vector<std::string> ov = switches;
  if (has_strength) {
    ov.push_back(strength.override_for(s));
    for (const std::string& k : also_keys) {
      FitParam p = strength;
      p.key = k;
      ov.push_back(p.override_for(s));
    }
  }
  return ov;
}

std::vector<std::string> Evaluator::model_overrides(const Model& m) const {
  std::vector<std::string> ov;
  for (std::size_t k = 0; k < phi_.size(); ++k) ov.push_back(phi_[k].override_for(m.phi[k]));
  if (m.cand)
    for (auto& o : m.cand->overrides(m.strength)) ov.push_back(o);
  return ov;
}

std::vector<std::optional<std::vector<Prediction>>>
Evaluator::predict(const std::vector<Model>& models, const std::vector<Point>& pts) {
  // Jobs: model x (data set, row) x replicate; each (ds, row) once per model.
  std::vector<std::pair<int, std::size_t>> rows;
  std::map<std::pair<int, std::size_t>, std::size_t> row_index;
  for (const Point& p : pts)
    if (row_index.emplace(std::make_pair(p.ds, p.row), rows.size()).second)
      rows.emplace_back(p.ds, p.row);
  std::vector<FarmJob> jobs;
  struct Slot {
    std::size_t model, row;
    int rep;
  };
  std::vector<Slot> slots;
  for (std::size_t m = 0; m < models.size(); ++m) {
    const auto mo = model_overrides(models[m]);
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const BoundData& d = data_[rows[k].first];
      for (int r = 0; r < d.replicates; ++r) {
        FarmJob j{d.config_path, d.scenario, d.row_overrides(rows[k].second)};
        j.overrides.insert(j.overrides.end(), mo.begin(), mo.end());
        if (!d.replicate_key.empty())
          j.overrides.push_back(fmt::format("{}={}", d.replicate_key, 1 + r));
        jobs.push_back(std::move(j));
        slots.push_back({m, k, r});
      }
    }
  }
  const std::vector<FarmResult> res = farm_.run(jobs);
  std::vector<std::optional<std::vector<Prediction>>> out(models.size());
  std::vector<bool> failed(models.size(), false);
  // values[model][row][output name] -> replicate values
  std::vector<std::vector<std::map<std::string, std::vector<double>>>> values(
      models.size(), std::vector<std::map<std::string, std::vector<double>>>(rows.size()));
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    const Slot& s = slots[j];
    if (!res[j].ok) {
      if (!failed[s.model])
        failure_ = fmt::format("a run failed at row {} of [data.{}]", rows[s.row].second + 1,
                               data_[rows[s.row].first].name);
      failed[s.model] = true;
      continue;
    }
    for (const auto& [name, v] : res[j].outputs) values[s.model][s.row][name].push_back(v);
  }
  for (std::size_t m = 0; m < models.size(); ++m) {
    if (failed[m]) continue;
    std::vector<Prediction> pr(pts.size());
    bool good = true;
    for (std::size_t i = 0; i < pts.size() && good; ++i) {
      const Point& p = pts[i];
      const std::string& out_name = data_[p.ds].compare[p.cmp].output;
      const auto& v = values[m][row_index.at({p.ds, p.row})][out_name];
      for (double x : v)
        if (!std::isfinite(x)) {
          good = false;
          failure_ = fmt::format("output '{}' is undefined at row {} of [data.{}]", out_name,
                                 p.row + 1, data_[p.ds].name);
        }
      const MeanSe ms = mean_se(v);
      pr[i] = {ms.mean, ms.se};
    }
    if (good) out[m] = std::move(pr);
  }
  return out;
}

std::vector<double> Evaluator::residuals(const std::vector<Prediction>& p,
                                         const std::vector<Point>& pts) {
  std::vector<double> r(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i)
    r[i] = (pts[i].y - p[i].mean) / std::sqrt(pts[i].sigma * pts[i].sigma + p[i].se * p[i].se);
  return r;
}

std::vector<std::vector<std::optional<std::vector<double>>>>
Evaluator::predict_at(const std::vector<Model>& models, int ds,
                      const std::vector<std::vector<std::string>>& conditions,
                      const std::vector<std::string>& outputs) {
  const BoundData& d = data_[ds];
  std::vector<FarmJob> jobs;
  for (const auto& cond : conditions)
    for (const Model& m : models) {
      const auto mo = model_overrides(m);
      for (int r = 0; r < d.replicates; ++r) {
        FarmJob j{d.config_path, d.scenario, cond};
        j.overrides.insert(j.overrides.end(), mo.begin(), mo.end());
        if (!d.replicate_key.empty())
          j.overrides.push_back(fmt::format("{}={}", d.replicate_key, 1 + r));
        jobs.push_back(std::move(j));
      }
    }
  const auto res = farm_.run(jobs);
  std::vector<std::vector<std::optional<std::vector<double>>>> out(
      conditions.size(), std::vector<std::optional<std::vector<double>>>(models.size()));
  std::size_t j = 0;
  for (std::size_t c = 0; c < conditions.size(); ++c)
    for (std::size_t m = 0; m < models.size(); ++m) {
      std::vector<double> mean(outputs.size(), 0.0);
      bool ok = true;
      for (int r = 0; r < d.replicates; ++r, ++j) {
        if (!res[j].ok) ok = false;
        for (std::size_t k = 0; ok && k < outputs.size(); ++k)
          mean[k] += res[j].outputs.at(outputs[k]) / d.replicates;
      }
      if (ok) out[c][m] = mean;
    }
  return out;
}

} // namespace pstac::studies
