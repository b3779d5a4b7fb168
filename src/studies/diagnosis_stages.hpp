// The stages of a diagnosis on one shared state: held-out split, avatar refit and misfit,
// screening by signatures, refit and judgement of the survivors, separating-measurement probe.
#pragma once

#include "scenarios/registry.hpp"
#include "studies/diagnosis_config.hpp"
#include "studies/diagnosis_model.hpp"
#include "studies/diagnosis_report.hpp"
#include "studies/least_squares.hpp"
#include "studies/run_farm.hpp"

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace pstac::studies {

// A candidate's screening: its best linearised-refit gain and its signature (the change of
// the training residuals with the avatar parameters' directions projected out).
struct Screen {
  bool ok = false;
  double gain = 0, best_strength = 0;
  std::vector<double> signature;
  nlohmann::json j;
  bool survived() const { return ok && j.value("survived", false); }
};

// A survivor's refit: model, chi2, BIC, interval and the likelihood ratio against the avatar.
struct Fit {
  bool ok = false;
  Model model;
  double chi2 = 0, bic = 0, lo = 0, hi = 0, lr = 0;
  bool excludes_nesting = true;
  nlohmann::json j;
};

struct Study {
  Study(DiagnosisInputs inputs, const scenarios::RunContext& c, bool is_root)
      : in(std::move(inputs)), ctx(c), root(is_root) {}
  DiagnosisInputs in;
  const scenarios::RunContext& ctx;
  bool root = false;
  std::vector<Point> pts, train, held;
  std::unique_ptr<RunFarm> farm;
  std::unique_ptr<Evaluator> eval;
  LsqSettings lsq;

  // Filled by the stages, in this order.
  Model given, av_model;          // the avatar as given, and refitted on the training points
  LsqResult av;                   // the avatar's refit (its Jacobian serves the screening)
  std::vector<Prediction> av_all; // refitted avatar at every point
  std::vector<double> r_av, r_av_held;
  double chi2_all = 0, dof = 0, p_misfit = 1, bic_av = 0;
  bool misfit_significant = false;
  std::vector<Screen> screens;
  nlohmann::json confounded = nlohmann::json::array(); // pairs of parallel signatures
  std::vector<Fit> fits;
  std::vector<double> heldout_gain; // per held-out point, -inf where not judged
  std::vector<bool> accepted;

  void say(const std::string& line) const;
  // Model for a point u of the unit box: the avatar parameters first, then the strength.
  Model model_at(const std::vector<double>& u, const Candidate* c, double fixed_strength,
                 bool strength_free) const;
  // Residuals on `on` of the models at the unit points (empty where the runs failed).
  BatchResiduals residuals_fn(const Candidate* c, double fixed_strength, bool strength_free,
                              const std::vector<Point>& on);
  std::vector<double> unit_phi(const std::vector<double>& values) const;
};

// Points of every data set, with held-out rows spread over the first condition's range from
// a seeded offset. Throws InputError when too few remain for the fits or the judgement.
void split_points(Study& st, std::uint64_t seed, const std::string& where);
// The avatar as given and refitted; fills misfit (chi2, p, patterns). Returns why it cannot
// decide (its simulations failed), or an empty string.
std::string fit_avatar(Study& st, nlohmann::json& misfit);
// Screens every candidate and finds the confounded pairs among the survivors.
void screen_candidates(Study& st);
// Refits the survivors and judges them on the held-out points; returns the candidates' JSON.
nlohmann::json judge_candidates(Study& st);
// The measurement that separates two fitted models most, in units of the measured scatter
// and of both fits' own spread over their intervals.
nlohmann::json separating_measurement(Study& st, const Fit& fa, const Fit& fb);
// Every point with the refitted avatar's and the answer's predictions.
std::vector<ResidualRow> residual_rows(const Study& st,
                                       const std::optional<std::vector<Prediction>>& chosen);
nlohmann::json params_json(const Study& st, const Model& m);

} // namespace pstac::studies
