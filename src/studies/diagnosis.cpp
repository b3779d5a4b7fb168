// Study "diagnose" (docs/diagnosis.md). Given measured series bound to scenarios, the avatar's
// refittable parameters and a catalogue of candidate extensions (each nesting the avatar at
// one strength), it
//   1. splits the rows into training and held-out parts (seeded),
//   2. refits the avatar's own parameters on the training part and reports the misfit:
//      standardised residuals, chi2/dof and its p-value, and the residuals' pattern against
//      each condition (rank correlation, permutation test),
//   3. screens each candidate by its signature: the change of the training residuals at a few
//      strengths, with the part the avatar's parameters can absorb projected out (linearised
//      refit); candidates that cannot lower chi2 by a 1-dof significant amount are dropped,
//      and nearly parallel signatures are called confounded,
//   4. refits each survivor (avatar parameters + strength), finds its interval (profile
//      likelihood or Wald), and accepts it only if the held-out chi2 falls by more than
//      gain_sigmas times sqrt(2 n_heldout) (the scatter of the held-out chi2 of a right
//      model), BIC agrees and the interval excludes nesting,
//   5. answers: a named cause, "confounded" (with the measurement that would separate them),
//      "no extension justified" or "unexplained"; never a forced pick.
#include "studies/diagnosis.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "io/atomic_file.hpp"
#include "io/summary_json.hpp"
#include "studies/avatar.hpp"
#include "studies/binding.hpp"
#include "studies/diagnosis_model.hpp"
#include "studies/diagnosis_report.hpp"
#include "studies/least_squares.hpp"
#include "studies/misfit_stats.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <numeric>
#include <random>

namespace pstac::studies {

namespace {

using config::Dim;
using config::Type;
using nlohmann::json;

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "diagnose";
  s.help = "Diagnosis: misfit of an avatar against measured data, screening, refit and "
           "held-out selection of catalogue extensions.";
  auto& d = s.section("diagnose");
  d.help = "Settings of the diagnosis (docs/diagnosis.md).";
  d.keys = {
      config::key("refit", Type::String, Dim::None, "",
                  "Avatar parameters refitted with every model: 'KEY LO HI, ...' (units allowed)."),
      config::key("holdout", Type::Real, Dim::None, "0.3",
                  "Fraction of each data set's rows held out of every fit (spread over the range "
                  "of its first condition).",
                  0.05, 0.8),
      config::key("seed", Type::Integer, Dim::None, "1", "Seed of the held-out split.", 0, 1e18),
      config::key("significance", Type::Real, Dim::None, "0.05",
                  "Level of the misfit, screening and pattern tests.", 1e-6, 0.5),
      config::key("confidence", Type::Real, Dim::None, "0.95",
                  "Confidence of the fitted strength's interval.", 0.5, 0.9999),
      config::key("confounding", Type::Real, Dim::None, "0.95",
                  "|cos| of two signatures above which the candidates are confounded.", 0, 1),
      config::key("gain_sigmas", Type::Real, Dim::None, "2",
                  "Held-out chi2 gain needed, in units of sqrt(2 n_heldout) (the scatter of "
                  "the held-out chi2 of a right model).",
                  0, 10),
      config::choice("interval", {"profile", "wald"}, "profile",
                     "Interval of the strength: profile likelihood (refits) or Wald (cheap)."),
      config::key("fd_step", Type::Real, Dim::None, "0.001",
                  "Finite-difference step of the fits, fraction of each range (noisy "
                  "experiments need more).",
                  1e-6, 0.5),
      config::key("max_iterations", Type::Integer, Dim::None, "25",
                  "Levenberg-Marquardt iterations per fit.", 1, 1000),
      config::key("screen_strengths", Type::String, Dim::None,
                  "0.02, 0.05, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.7, 1",
                  "Screening strengths, as fractions of the way from nesting to the range end."),
      config::key("permutations", Type::Integer, Dim::None, "2000",
                  "Permutations of the pattern tests.", 10, 1e7),
      config::key("probe", Type::String, Dim::None, "",
                  "Extra conditions to probe for a separating measurement: 'KEY LO HI, ...'."),
      config::key("probe_points", Type::Integer, Dim::None, "9", "Probe values per condition.", 2,
                  1000),
      config::key("probe_extend", Type::Real, Dim::None, "0.5",
                  "Probe each measured condition this fraction of its span beyond its range.", 0,
                  10),
      config::key("ranks_per_run", Type::Integer, Dim::None, "1",
                  "MPI ranks per simulation; the others run other simulations at once.", 1, 1e6),
      config::key("resume", Type::Bool, Dim::None, "on",
                  "Reuse the runs logged in runs.tsv by an earlier run of this study."),
      config::key("avatar", Type::String, Dim::None, "extended-avatar.ini",
                  "Extended avatar file to write (relative to the output dir)."),
  };
  auto& data = s.section("data");
  data.family = true;
  data.instance_parts = 1;
  data.required = true;
  data.help = "A measured series and its binding: [data.NAME].";
  data.keys = {
      config::required(config::existing_file("file", "Measured data (docs/measured-data.md).")),
      config::required(
          config::existing_file("config", "Scenario config the avatar runs at these conditions.")),
      config::key("conditions", Type::String, Dim::None, "",
                  "Condition columns and the keys they set: 'COLUMN:section.key, ...'."),
      config::required(config::key("compare", Type::String, Dim::None, "",
                                   "Measured columns and the outputs they are compared with: "
                                   "'COLUMN:output, ...'.")),
      config::key("replicates", Type::Integer, Dim::None, "1",
                  "Simulations per row (chaotic experiments: their scatter enters the residual).",
                  1, 1000),
      config::key("replicate_key", Type::String, Dim::None, "",
                  "Integer key set to 1..replicates (e.g. simulation.seed)."),
  };
  auto& cand = s.section("candidate");
  cand.family = true;
  cand.instance_parts = 1;
  cand.help = "A candidate extension of the catalogue: [candidate.NAME].";
  cand.keys = {
      config::key("help", Type::String, Dim::None, "", "What the extension is, for the report."),
      config::key("switch", Type::String, Dim::None, "",
                  "Overrides that turn it on: 'section.key=value, ...'."),
      config::key("parameter", Type::String, Dim::None, "",
                  "Key its strength sets (empty: a switch without strength)."),
      config::choice("map", {"identity", "inverse"}, "identity",
                     "The key gets the strength (identity) or 1/strength (inverse)."),
      config::key("range", Type::String, Dim::None, "", "Strength range 'LO, HI' (units allowed)."),
      config::key("nesting", Type::String, Dim::None, "",
                  "Strength at which the candidate is the avatar (required with a parameter)."),
  };
  auto& out = s.section("output");
  out.help = "Study directory: diagnosis.json, diagnosis.md, residuals.csv, runs.tsv, avatar.";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/diagnose", "Directory.")};
  return s;
}

std::string where_of(const config::Config& cfg, const std::string& section,
                     const std::string& key) {
  if (cfg.user_set(section, key)) {
    const auto& w = cfg.value(section, key).where;
    if (w.line > 0) return fmt::format("{}:{}: [{}] {}", w.file, w.line, section, key);
  }
  return fmt::format("{}: [{}] {}", cfg.source_file(), section, key);
}

// "file:line: [data.NAME]" of a section, from its first key the user wrote.
std::string section_where(const config::Config& cfg, const std::string& section) {
  for (const char* key : {"file", "config", "compare", "conditions"})
    if (cfg.user_set(section, key) && cfg.value(section, key).where.line > 0)
      return fmt::format("{}:{}: [{}]", cfg.value(section, key).where.file,
                         cfg.value(section, key).where.line, section);
  return fmt::format("{}: [{}]", cfg.source_file(), section);
}

double parse_value(const std::string& text, Dim dim, const std::string& where) {
  std::string err;
  const auto v = units::parse(trim_text(text), dim, err);
  if (!v) throw InputError(where + ": '" + text + "': " + err);
  return *v;
}

// "KEY LO HI, ..." -> parameters; every key must exist in every data set's scenario.
std::vector<FitParam> parse_params(const std::string& text, const std::vector<BoundData>& data,
                                   const std::string& where) {
  std::vector<FitParam> out;
  for (const std::string& item : split_list(text)) {
    const auto words = split_list(item, ' ');
    if (words.size() != 3) throw InputError(where + ": '" + item + "' is not 'KEY LO HI'");
    FitParam p;
    p.key = words[0];
    const config::KeySpec* spec = nullptr;
    for (const auto& d : data) spec = &require_key(d.scenario, p.key, where);
    p.lo = parse_value(words[1], spec->dim, where);
    p.hi = parse_value(words[2], spec->dim, where);
    if (!(p.hi > p.lo)) throw InputError(where + ": '" + item + "' needs LO < HI");
    if (p.lo < spec->min || p.hi > spec->max)
      throw InputError(fmt::format("{}: range of '{}' leaves the key's allowed range [{}, {}]",
                                   where, p.key, spec->min, spec->max));
    out.push_back(p);
  }
  return out;
}

Candidate parse_candidate(const config::Config& cfg, const std::string& name,
                          const std::vector<BoundData>& data) {
  const std::string s = "candidate." + name;
  Candidate c;
  c.name = name;
  c.help = cfg.string(s, "help");
  for (const std::string& sw : split_list(cfg.string(s, "switch"))) {
    const auto eq = sw.find('=');
    if (eq == std::string::npos)
      throw InputError(where_of(cfg, s, "switch") + ": '" + sw + "' is not 'section.key=value'");
    for (const auto& d : data)
      require_key(d.scenario, trim_text(sw.substr(0, eq)), where_of(cfg, s, "switch"));
    c.switches.push_back(trim_text(sw.substr(0, eq)) + "=" + trim_text(sw.substr(eq + 1)));
  }
  const std::string param = cfg.string(s, "parameter");
  if (param.empty()) {
    if (c.switches.empty())
      throw InputError(where_of(cfg, s, "switch") + ": a candidate needs a switch or a parameter");
    return c;
  }
  c.has_strength = true;
  c.strength.key = param;
  c.strength.inverse = cfg.string(s, "map") == "inverse";
  const config::KeySpec* spec = nullptr;
  for (const auto& d : data) spec = &require_key(d.scenario, param, where_of(cfg, s, "parameter"));
  const Dim dim = c.strength.inverse ? Dim::None : spec->dim;
  if (c.strength.inverse && spec->dim != Dim::None)
    throw InputError(where_of(cfg, s, "map") + ": map = inverse needs a plain-number key");
  const auto range = split_list(cfg.string(s, "range"));
  if (range.size() != 2)
    throw InputError(where_of(cfg, s, "range") + ": give the strength range as 'LO, HI'");
  c.strength.lo = parse_value(range[0], dim, where_of(cfg, s, "range"));
  c.strength.hi = parse_value(range[1], dim, where_of(cfg, s, "range"));
  if (!(c.strength.hi > c.strength.lo))
    throw InputError(where_of(cfg, s, "range") + ": needs LO < HI");
  if (!cfg.user_set(s, "nesting") || trim_text(cfg.string(s, "nesting")).empty())
    throw InputError(fmt::format("{}: [{}] has a parameter but no nesting value: give the "
                                 "strength at which the candidate is the avatar (e.g. nesting = 0)",
                                 cfg.source_file(), s));
  c.nesting = parse_value(cfg.string(s, "nesting"), dim, where_of(cfg, s, "nesting"));
  if (c.nesting < c.strength.lo || c.nesting > c.strength.hi)
    throw InputError(where_of(cfg, s, "nesting") + ": the nesting value lies outside the range");
  return c;
}

// Projection onto the complement of J's columns (n x p row-major): P r = r - J (J^T J)^+ J^T r.
std::vector<double> project_out(const std::vector<double>& jac, std::size_t p,
                                const std::vector<double>& r) {
  if (p == 0) return r;
  const std::size_t n = r.size();
  std::vector<double> a(p * p, 0.0), b(p, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < p; ++k) {
      b[k] += jac[i * p + k] * r[i];
      for (std::size_t l = 0; l < p; ++l) a[k * p + l] += jac[i * p + k] * jac[i * p + l];
    }
  // Small p: Gauss-Jordan with a ridge for rank-deficient columns.
  std::vector<double> x = b;
  for (std::size_t k = 0; k < p; ++k) a[k * p + k] += 1e-12 * (1.0 + a[k * p + k]);
  for (std::size_t k = 0; k < p; ++k) {
    const double piv = a[k * p + k];
    for (std::size_t l = 0; l < p; ++l) a[k * p + l] /= piv;
    x[k] /= piv;
    for (std::size_t m = 0; m < p; ++m) {
      if (m == k) continue;
      const double f = a[m * p + k];
      for (std::size_t l = 0; l < p; ++l) a[m * p + l] -= f * a[k * p + l];
      x[m] -= f * x[k];
    }
  }
  std::vector<double> out = r;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t k = 0; k < p; ++k) out[i] -= jac[i * p + k] * x[k];
  return out;
}

double cosine(const std::vector<double>& a, const std::vector<double>& b) {
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab += a[i] * b[i];
    aa += a[i] * a[i];
    bb += b[i] * b[i];
  }
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
}

std::vector<Point> subset(const std::vector<Point>& pts, bool held) {
  std::vector<Point> out;
  for (const Point& p : pts)
    if (p.held_out == held) out.push_back(p);
  return out;
}

// Everything the study keeps between its stages.
struct Study {
  Study(const config::Config& c, const scenarios::RunContext& x) : cfg(c), ctx(x) {}
  const config::Config& cfg;
  const scenarios::RunContext& ctx;
  bool root = false;
  std::vector<BoundData> data;
  std::vector<FitParam> phi;
  std::vector<Candidate> cands;
  std::vector<Point> pts, train, held;
  std::unique_ptr<RunFarm> farm;
  std::unique_ptr<Evaluator> eval;
  LsqSettings lsq;

  void say(const std::string& line) const {
    if (root && !ctx.quiet) {
      std::printf("pstac: diagnose: %s\n", line.c_str());
      std::fflush(stdout);
    }
  }

  // Model for a point u of the unit box: phi first, then the strength (if any).
  Model model_at(const std::vector<double>& u, const Candidate* c, double fixed_strength,
                 bool strength_free) const {
    Model m;
    m.cand = c;
    for (std::size_t k = 0; k < phi.size(); ++k) m.phi.push_back(phi[k].from_unit(u[k]));
    if (c && c->has_strength)
      m.strength = strength_free ? c->strength.from_unit(u[phi.size()]) : fixed_strength;
    return m;
  }

  // Residuals on `on` of the models at the unit points.
  BatchResiduals residuals_fn(const Candidate* c, double fixed_strength, bool strength_free,
                              const std::vector<Point>& on) {
    return
        [this, c, fixed_strength, strength_free, &on](const std::vector<std::vector<double>>& us) {
          std::vector<Model> ms;
          for (const auto& u : us) ms.push_back(model_at(u, c, fixed_strength, strength_free));
          const auto preds = eval->predict(ms, on);
          std::vector<std::vector<double>> out(us.size());
          for (std::size_t k = 0; k < us.size(); ++k)
            if (preds[k]) out[k] = Evaluator::residuals(*preds[k], on);
          return out;
        };
  }

  std::vector<double> unit_phi(const std::vector<double>& values) const {
    std::vector<double> u;
    for (std::size_t k = 0; k < phi.size(); ++k) u.push_back(phi[k].to_unit(values[k]));
    return u;
  }
};

json params_json(const Study& st, const Model& m) {
  json j = json::object();
  for (std::size_t k = 0; k < st.phi.size(); ++k) j[st.phi[k].key] = m.phi[k];
  return j;
}

// Pattern of the residuals against each condition: trend and magnitude correlations.
json misfit_patterns(const Study& st, const std::vector<double>& r, double alpha, int perms) {
  json list = json::array();
  int tests = 0;
  for (std::size_t d = 0; d < st.data.size(); ++d)
    tests += static_cast<int>(st.data[d].compare.size() * st.data[d].conditions.size()) * 2;
  std::uint64_t seed = 12345;
  for (std::size_t d = 0; d < st.data.size(); ++d) {
    const BoundData& bd = st.data[d];
    for (std::size_t c = 0; c < bd.compare.size(); ++c) {
      for (const auto& cond : bd.conditions) {
        std::vector<double> x, y, ay;
        double worst = 0, worst_at = 0, lo = INFINITY, hi = -INFINITY;
        for (std::size_t i = 0; i < st.pts.size(); ++i) {
          const Point& p = st.pts[i];
          if (p.ds != static_cast<int>(d) || p.cmp != static_cast<int>(c)) continue;
          const double xv = bd.data.rows[p.row][cond.index];
          x.push_back(xv);
          y.push_back(r[i]);
          ay.push_back(std::fabs(r[i]));
          if (std::fabs(r[i]) > worst) {
            worst = std::fabs(r[i]);
            worst_at = xv;
          }
          if (std::fabs(r[i]) > 2.0) {
            lo = std::min(lo, xv);
            hi = std::max(hi, xv);
          }
        }
        if (x.empty() ||
            *std::min_element(x.begin(), x.end()) == *std::max_element(x.begin(), x.end()))
          continue; // a condition that does not vary has no pattern
        json j;
        j["data"] = bd.name;
        j["column"] = bd.compare[c].column;
        j["condition"] = cond.column;
        j["condition_unit_si"] = bd.data.columns[cond.index].si_unit;
        j["max_abs_residual"] = worst;
        j["at_condition"] = worst_at;
        if (std::isfinite(lo)) j["beyond_2_sigma"] = {lo, hi};
        const double t = spearman(x, y), m = spearman(x, ay);
        const double pt = permutation_p_value(x, y, perms, seed++);
        const double pm = permutation_p_value(x, ay, perms, seed++);
        j["trend_correlation"] = t;
        j["trend_p"] = pt;
        j["magnitude_correlation"] = m;
        j["magnitude_p"] = pm;
        // Bonferroni over every pattern test of the study.
        j["significant"] = std::min(pt, pm) * tests < alpha;
        list.push_back(j);
      }
    }
  }
  return list;
}

struct Screen {
  bool ok = false;
  double gain = 0, best_strength = 0;
  std::vector<double> signature; // projected change of the training residuals
  json j;
};

Screen screen(Study& st, const Candidate& c, const std::vector<double>& r0, const LsqResult& av,
              const Model& av_model, const std::vector<double>& fractions, double q1) {
  Screen out;
  std::vector<double> strengths;
  if (c.has_strength) {
    for (double f : fractions) {
      if (c.strength.hi > c.nesting)
        strengths.push_back(c.nesting + f * (c.strength.hi - c.nesting));
      if (c.strength.lo < c.nesting)
        strengths.push_back(c.nesting - f * (c.nesting - c.strength.lo));
    }
  } else {
    strengths.push_back(0.0);
  }
  std::vector<Model> ms;
  for (double s : strengths) {
    Model m = av_model;
    m.cand = &c;
    m.strength = s;
    ms.push_back(m);
  }
  const auto preds = st.eval->predict(ms, st.train);
  const double chi0 = sum_squares(r0);
  json probes = json::array();
  out.gain = -INFINITY;
  for (std::size_t k = 0; k < ms.size(); ++k) {
    if (!preds[k]) continue;
    out.ok = true;
    const auto rk = Evaluator::residuals(*preds[k], st.train);
    // Without the avatar's Jacobian (its difference runs failed) nothing is projected out.
    const std::size_t p_phi = av.jac.size() == rk.size() * st.phi.size() ? st.phi.size() : 0;
    const auto pr = project_out(av.jac, p_phi, rk);
    const double gain = chi0 - sum_squares(pr);
    probes.push_back(
        {{"strength", strengths[k]}, {"chi2", sum_squares(rk)}, {"linear_refit_gain", gain}});
    if (gain > out.gain) {
      out.gain = gain;
      out.best_strength = strengths[k];
      std::vector<double> delta(rk.size());
      for (std::size_t i = 0; i < rk.size(); ++i) delta[i] = rk[i] - r0[i];
      out.signature = project_out(av.jac, p_phi, delta);
    }
  }
  out.j["probes"] = probes;
  if (!out.ok) {
    out.j["survived"] = false;
    out.j["message"] = "cannot decide for this candidate, because its simulations failed: " +
                       st.eval->last_failure();
    return out;
  }
  out.j["gain"] = out.gain;
  out.j["threshold"] = q1;
  out.j["best_strength"] = out.best_strength;
  out.j["survived"] = out.gain > q1;
  out.j["message"] = out.gain > q1 ? "its signature can explain part of the residual"
                                   : "dropped: its signature cannot explain the residual "
                                     "(linearised refit gain below the 1-dof threshold)";
  return out;
}

struct Fit {
  bool ok = false;
  Model model;
  double chi2 = 0, bic = 0, lo = 0, hi = 0, lr = 0;
  bool excludes_nesting = true;
  json j;
};

// Profile chi2 at a fixed strength: the avatar parameters refitted.
double profile_chi2(Study& st, const Candidate& c, double s, const std::vector<double>& u_phi) {
  if (c.has_strength && s == c.nesting) {
    // The avatar itself, refitted from the same start.
    const auto f = st.residuals_fn(nullptr, 0.0, false, st.train);
    const LsqResult r = least_squares(f, u_phi, st.lsq);
    return r.ok ? r.chi2 : INFINITY;
  }
  const auto f = st.residuals_fn(&c, s, false, st.train);
  const LsqResult r = least_squares(f, u_phi, st.lsq);
  return r.ok ? r.chi2 : INFINITY;
}

Fit refit(Study& st, const Candidate& c, const Screen& sc, const Model& av_model, double chi2_av,
          double bic_av, double conf, const std::string& interval) {
  Fit out;
  std::vector<double> u0 = st.unit_phi(av_model.phi);
  if (c.has_strength) u0.push_back(c.strength.to_unit(sc.best_strength));
  const auto f = st.residuals_fn(&c, 0.0, true, st.train);
  const LsqResult r = least_squares(f, u0, st.lsq);
  if (!r.ok) {
    out.j["message"] = "cannot decide for this candidate, because its simulations failed: " +
                       st.eval->last_failure();
    return out;
  }
  out.ok = true;
  out.model = st.model_at(r.u, &c, 0.0, true);
  out.chi2 = r.chi2;
  const double n = static_cast<double>(st.train.size());
  const double k = static_cast<double>(st.phi.size() + (c.has_strength ? 1 : 0));
  out.bic = r.chi2 + k * std::log(n);
  out.lr = chi2_av - r.chi2;
  out.j["params"] = params_json(st, out.model);
  out.j["chi2_train"] = r.chi2;
  out.j["bic"] = out.bic;
  out.j["bic_avatar"] = bic_av;
  out.j["likelihood_ratio"] = out.lr;
  out.j["likelihood_ratio_p"] = chi2_p_value(std::max(out.lr, 0.0), 1.0);
  out.j["fit_evaluations"] = r.evaluations;
  if (!c.has_strength) return out;
  const double s_hat = out.model.strength;
  out.j["strength"] = s_hat;
  out.j["strength_key"] = c.strength.key;
  out.j["nesting"] = c.nesting;
  out.j["range"] = {c.strength.lo, c.strength.hi};
  const double q = chi2_quantile_upper(1.0 - conf, 1.0);
  const std::vector<double> u_phi(r.u.begin(), r.u.begin() + static_cast<long>(st.phi.size()));
  if (interval == "wald") {
    const std::size_t p = r.u.size();
    const double dof = std::max(1.0, n - k);
    const double scale = std::max(1.0, r.chi2 / dof);
    const double var = r.cov.empty() ? INFINITY : r.cov[(p - 1) * p + (p - 1)] * scale;
    const double se = std::sqrt(var) * (c.strength.hi - c.strength.lo);
    const double z = normal_quantile_two_sided(conf);
    out.lo = std::max(c.strength.lo, s_hat - z * se);
    out.hi = std::min(c.strength.hi, s_hat + z * se);
  } else {
    // Profile likelihood: where the refitted chi2 rises by the chi2(1) quantile.
    const double target = r.chi2 + q;
    auto edge = [&](double bound) {
      if (profile_chi2(st, c, bound, u_phi) <= target) return bound;
      double in = s_hat, outv = bound;
      for (int it = 0; it < 8; ++it) {
        const double mid = 0.5 * (in + outv);
        (profile_chi2(st, c, mid, u_phi) <= target ? in : outv) = mid;
      }
      return 0.5 * (in + outv);
    };
    out.lo = edge(c.strength.lo);
    out.hi = edge(c.strength.hi);
  }
  out.excludes_nesting = c.nesting < out.lo || c.nesting > out.hi;
  out.j["interval"] = {out.lo, out.hi};
  out.j["interval_method"] = interval;
  out.j["confidence"] = conf;
  out.j["interval_excludes_nesting"] = out.excludes_nesting;
  return out;
}

// The measurement that separates two fitted models most, in units of the measured scatter.
// A model's prediction spread at a probe: half the range of its predictions at the ends of its
// strength interval (the avatar parameters kept), so that a difference the fits' own
// uncertainty can produce is not taken for a separating measurement.
std::vector<double> spread_at(Study& st, const Fit& f, int ds, const std::vector<std::string>& cond,
                              const std::vector<std::string>& outs,
                              const std::vector<double>& mid) {
  std::vector<double> s(outs.size(), 0.0);
  if (!f.model.cand || !f.model.cand->has_strength) return s;
  for (double end : {f.lo, f.hi}) {
    Model m = f.model;
    m.strength = end;
    const auto p = st.eval->predict_row(m, ds, cond, outs);
    if (!p) continue;
    for (std::size_t o = 0; o < outs.size(); ++o)
      s[o] = std::max(s[o], std::fabs((*p)[o] - mid[o]));
  }
  return s;
}

json separating_measurement(Study& st, const Fit& fa, const Fit& fb, int n_probe, double extend,
                            const std::vector<FitParam>& extra) {
  const Model& a = fa.model;
  const Model& b = fb.model;
  json best;
  double best_score = -1;
  for (std::size_t d = 0; d < st.data.size(); ++d) {
    const BoundData& bd = st.data[d];
    std::vector<std::string> outs;
    std::vector<double> sig;
    for (const auto& cmp : bd.compare) {
      outs.push_back(cmp.output);
      std::vector<double> s;
      for (const auto& row : bd.data.rows) s.push_back(row[cmp.sigma_index]);
      std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
      sig.push_back(s[s.size() / 2]);
    }
    // Conditions to probe: each measured one beyond its range, then the extra keys.
    struct Probe {
      std::string key, label;
      double lo, hi;
    };
    std::vector<Probe> probes;
    for (const auto& c : bd.conditions) {
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& row : bd.data.rows) {
        lo = std::min(lo, row[c.index]);
        hi = std::max(hi, row[c.index]);
      }
      const double span = hi > lo ? hi - lo : std::max(std::fabs(lo), 1e-12);
      const config::KeySpec& k = require_key(bd.scenario, c.key, "probe");
      probes.push_back({c.key, c.column, std::max(k.min, lo - extend * span),
                        std::min(k.max, hi + extend * span)});
    }
    for (const auto& e : extra) probes.push_back({e.key, e.key, e.lo, e.hi});
    // Other conditions from the middle row of the data set.
    const std::size_t mid = bd.rows() / 2;
    for (const Probe& pr : probes) {
      for (int k = 0; k < n_probe; ++k) {
        const double v = pr.lo + (pr.hi - pr.lo) * k / std::max(1, n_probe - 1);
        std::vector<std::string> cond;
        for (const auto& c : bd.conditions)
          if (c.key != pr.key)
            cond.push_back(fmt::format("{}={:.17g}", c.key, bd.data.rows[mid][c.index]));
        cond.push_back(fmt::format("{}={:.17g}", pr.key, v));
        const auto pa = st.eval->predict_row(a, static_cast<int>(d), cond, outs);
        const auto pb = st.eval->predict_row(b, static_cast<int>(d), cond, outs);
        if (!pa || !pb) continue;
        const auto sa = spread_at(st, fa, static_cast<int>(d), cond, outs, *pa);
        const auto sb = spread_at(st, fb, static_cast<int>(d), cond, outs, *pb);
        for (std::size_t o = 0; o < outs.size(); ++o) {
          const double score = std::fabs((*pa)[o] - (*pb)[o]) /
                               std::sqrt(sig[o] * sig[o] + sa[o] * sa[o] + sb[o] * sb[o]);
          if (score > best_score) {
            best_score = score;
            best = {{"data", bd.name},
                    {"condition", pr.label},
                    {"key", pr.key},
                    {"value_si", v},
                    {"output", outs[o]},
                    {"column", bd.compare[o].column},
                    {"prediction_a", (*pa)[o]},
                    {"prediction_b", (*pb)[o]},
                    {"spread_a", sa[o]},
                    {"spread_b", sb[o]},
                    {"difference_in_sigmas", score}};
          }
        }
      }
    }
  }
  if (best_score >= 0) best["separates"] = best_score >= 2.0;
  return best;
}

std::string conditions_text(const BoundData& d, std::size_t row) {
  std::string s;
  for (const auto& c : d.conditions)
    s += fmt::format("{}{}={:.6g}", s.empty() ? "" : ";", c.key, d.data.rows[row][c.index]);
  return s;
}

int run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  Study st(cfg, ctx);
  st.root = rank == 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path dir = cfg.string("output", "dir");
  const double alpha = cfg.real("diagnose", "significance");
  const double conf = cfg.real("diagnose", "confidence");
  const double conf_thr = cfg.real("diagnose", "confounding");
  const double k_sig = cfg.real("diagnose", "gain_sigmas");
  const std::string interval = cfg.string("diagnose", "interval");

  // Data sets and their bindings.
  for (const std::string& name : cfg.instances("data")) {
    const std::string s = "data." + name;
    st.data.push_back(bind_data(name, cfg.string(s, "file"), cfg.string(s, "config"),
                                cfg.string(s, "conditions"), cfg.string(s, "compare"),
                                static_cast<int>(cfg.integer(s, "replicates")),
                                cfg.string(s, "replicate_key"), section_where(cfg, s), ctx.comm));
  }
  st.phi =
      parse_params(cfg.string("diagnose", "refit"), st.data, where_of(cfg, "diagnose", "refit"));
  const std::vector<FitParam> extra_probe =
      parse_params(cfg.string("diagnose", "probe"), st.data, where_of(cfg, "diagnose", "probe"));
  for (const std::string& name : cfg.instances("candidate"))
    st.cands.push_back(parse_candidate(cfg, name, st.data));
  std::vector<double> fractions;
  for (const auto& f : split_list(cfg.string("diagnose", "screen_strengths")))
    fractions.push_back(parse_value(f, Dim::None, where_of(cfg, "diagnose", "screen_strengths")));

  // Points and the held-out split (seeded per data set; every rank draws the same).
  std::mt19937_64 rng(static_cast<std::uint64_t>(cfg.integer("diagnose", "seed")));
  for (std::size_t d = 0; d < st.data.size(); ++d) {
    const BoundData& bd = st.data[d];
    // Held-out rows spread over the range of the first condition: every (1/holdout)-th row in
    // that condition's order from a seeded offset, so that an effect living in one part of
    // the range is not held out by chance alone (nor never held out).
    std::vector<std::size_t> order(bd.rows());
    std::iota(order.begin(), order.end(), 0);
    if (!bd.conditions.empty())
      std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) {
        return bd.data.rows[a][bd.conditions[0].index] < bd.data.rows[b][bd.conditions[0].index];
      });
    const double frac = cfg.real("diagnose", "holdout");
    const auto n_held = static_cast<std::size_t>(std::lround(frac * bd.rows()));
    std::vector<bool> held(bd.rows(), false);
    const double stride = static_cast<double>(bd.rows()) / std::max<std::size_t>(n_held, 1);
    const double offset = std::uniform_real_distribution<double>(0.0, stride)(rng);
    for (std::size_t k = 0; k < n_held; ++k)
      held[order[std::min(bd.rows() - 1, static_cast<std::size_t>(offset + k * stride))]] = true;
    for (std::size_t row = 0; row < bd.rows(); ++row)
      for (std::size_t c = 0; c < bd.compare.size(); ++c)
        st.pts.push_back({static_cast<int>(d), row, static_cast<int>(c),
                          bd.data.rows[row][bd.compare[c].index],
                          bd.data.rows[row][bd.compare[c].sigma_index], held[row]});
  }
  st.train = subset(st.pts, false);
  st.held = subset(st.pts, true);
  const std::size_t n_fit = st.phi.size() + 1;
  if (st.held.size() < 3 || st.train.size() < n_fit + 2)
    throw InputError(fmt::format("{}: cannot decide, because there are too few measurements to "
                                 "hold any out: {} points ({} training, {} held out); the fits "
                                 "need at least {} training points and the judgement 3 held-out "
                                 "ones (add rows or change [diagnose] holdout)",
                                 cfg.source_file(), st.pts.size(), st.train.size(), st.held.size(),
                                 n_fit + 2));

  if (st.root) std::filesystem::create_directories(dir);
  MPI_Barrier(ctx.comm);
  if (st.root) io::write_text_atomic(dir / "config.ini", cfg.effective_ini());
  st.farm = std::make_unique<RunFarm>(ctx.comm,
                                      static_cast<int>(cfg.integer("diagnose", "ranks_per_run")),
                                      dir, cfg.boolean("diagnose", "resume"), ctx.quiet);
  st.eval = std::make_unique<Evaluator>(st.data, st.phi, *st.farm);
  st.lsq.fd_step = cfg.real("diagnose", "fd_step");
  st.lsq.max_iterations = static_cast<int>(cfg.integer("diagnose", "max_iterations"));
  st.say(fmt::format("{} data set(s), {} points ({} training, {} held out), {} avatar "
                     "parameter(s), {} candidate(s), {} run group(s)",
                     st.data.size(), st.pts.size(), st.train.size(), st.held.size(), st.phi.size(),
                     st.cands.size(), st.farm->groups()));

  json doc;
  doc["study"] = "diagnose";
  json jdata = json::array();
  for (const auto& d : st.data) {
    json cols = json::array(), conds = json::array();
    for (const auto& c : d.compare)
      cols.push_back(
          {{"column", c.column}, {"output", c.output}, {"unit", d.data.columns[c.index].unit}});
    for (const auto& c : d.conditions)
      conds.push_back(
          {{"column", c.column}, {"key", c.key}, {"unit", d.data.columns[c.index].unit}});
    jdata.push_back({{"name", d.name},
                     {"file", d.data.source_file},
                     {"config", d.config_path},
                     {"scenario", d.scenario},
                     {"rows", d.rows()},
                     {"compare", cols},
                     {"conditions", conds},
                     {"replicates", d.replicates},
                     {"source", d.data.meta.count("source") ? d.data.meta.at("source") : ""}});
  }
  doc["data"] = jdata;
  doc["points"] = {
      {"total", st.pts.size()}, {"training", st.train.size()}, {"held_out", st.held.size()}};

  auto finish = [&](int code) {
    doc["runs"] = {{"simulations", st.farm->runs()},
                   {"cache_hits", st.farm->cache_hits()},
                   {"groups", st.farm->groups()}};
    doc["wall_seconds"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (st.root) {
      io::write_json_atomic(dir / "diagnosis.json", doc);
      io::write_text_atomic(dir / "diagnosis.md", diagnosis_markdown(doc));
      if (!ctx.quiet) {
        std::printf("pstac: diagnose: answer: %s\n", doc.value("summary", std::string()).c_str());
        std::printf("pstac: diagnose: report in %s (diagnosis.md, diagnosis.json, residuals.csv)\n",
                    dir.c_str());
      }
    }
    return code;
  };
  auto cannot_decide = [&](const std::string& why) {
    doc["answer"] = "cannot_decide";
    doc["summary"] = "cannot decide, because " + why;
    return finish(1);
  };

  // 1. The avatar as given, then with its own parameters refitted on the training part.
  Model given;
  {
    const config::Config base =
        config::load(st.data[0].config_path, {}, &scenarios::schema_of, ctx.comm);
    for (const auto& p : st.phi) {
      const auto dot = p.key.rfind('.');
      const double v = base.real(p.key.substr(0, dot), p.key.substr(dot + 1));
      given.phi.push_back(std::clamp(p.inverse ? 1.0 / v : v, p.lo, p.hi));
    }
  }
  const auto given_pred = st.eval->predict({given}, st.pts);
  if (!given_pred[0])
    return cannot_decide("the avatar's own simulations fail: " + st.eval->last_failure());
  const auto r_given = Evaluator::residuals(*given_pred[0], st.pts);
  st.say(fmt::format("avatar as given: chi2 = {:.4g} on {} points", sum_squares(r_given),
                     st.pts.size()));
  const auto f_av = st.residuals_fn(nullptr, 0.0, false, st.train);
  const LsqResult av = least_squares(f_av, st.unit_phi(given.phi), st.lsq);
  if (!av.ok) return cannot_decide("the avatar's refit fails: " + st.eval->last_failure());
  const Model av_model = st.model_at(av.u, nullptr, 0.0, false);
  const auto av_all_pred = st.eval->predict({av_model}, st.pts);
  if (!av_all_pred[0])
    return cannot_decide("the refitted avatar's simulations fail: " + st.eval->last_failure());
  const auto r_av = Evaluator::residuals(*av_all_pred[0], st.pts);
  const double chi2_all = sum_squares(r_av);
  const double dof = static_cast<double>(st.pts.size() - st.phi.size());
  const double p_misfit = chi2_p_value(chi2_all, dof);
  const bool misfit_significant = p_misfit < alpha;
  const double n_train = static_cast<double>(st.train.size());
  const double bic_av = av.chi2 + static_cast<double>(st.phi.size()) * std::log(n_train);
  json misfit;
  misfit["avatar_as_given"] = {{"params", params_json(st, given)},
                               {"chi2", sum_squares(r_given)},
                               {"chi2_per_dof", sum_squares(r_given) / st.pts.size()},
                               {"p_value", chi2_p_value(sum_squares(r_given), st.pts.size())}};
  misfit["refit"] = params_json(st, av_model);
  misfit["chi2"] = chi2_all;
  misfit["dof"] = dof;
  misfit["chi2_per_dof"] = chi2_all / dof;
  misfit["p_value"] = p_misfit;
  misfit["significant"] = misfit_significant;
  misfit["chi2_train"] = av.chi2;
  misfit["patterns"] =
      misfit_patterns(st, r_av, alpha, static_cast<int>(cfg.integer("diagnose", "permutations")));
  doc["misfit"] = misfit;
  st.say(fmt::format("avatar refitted: chi2/dof = {:.3g} (p = {:.3g}): {}", chi2_all / dof,
                     p_misfit,
                     misfit_significant ? "a significant misfit" : "consistent with the noise"));

  // 2. Screening by signatures, on the training part.
  const double q1 = chi2_quantile_upper(alpha, 1.0);
  const std::vector<double> r0 = av.r;
  std::vector<Screen> screens;
  for (const Candidate& c : st.cands) {
    screens.push_back(screen(st, c, r0, av, av_model, fractions, q1));
    st.say(fmt::format("screen {}: {}", c.name, screens.back().j.value("message", "")));
  }
  json confounded = json::array();
  for (std::size_t a = 0; a < st.cands.size(); ++a)
    for (std::size_t b = a + 1; b < st.cands.size(); ++b) {
      if (!screens[a].ok || !screens[b].ok || !screens[a].j["survived"].get<bool>() ||
          !screens[b].j["survived"].get<bool>())
        continue;
      const double cs = cosine(screens[a].signature, screens[b].signature);
      if (std::fabs(cs) > conf_thr)
        confounded.push_back({{"a", st.cands[a].name}, {"b", st.cands[b].name}, {"cosine", cs}});
    }
  doc["confounded_pairs"] = confounded;

  // 3. Refit the survivors and judge them on the held-out points.
  const auto av_held_pred = st.eval->predict({av_model}, st.held);
  if (!av_held_pred[0])
    return cannot_decide("the refitted avatar's held-out simulations fail: " +
                         st.eval->last_failure());
  const auto r_av_held = Evaluator::residuals(*av_held_pred[0], st.held);
  json jc = json::array();
  std::vector<Fit> fits(st.cands.size());
  std::vector<double> heldout_gain(st.cands.size(), -INFINITY);
  std::vector<bool> accepted(st.cands.size(), false);
  for (std::size_t k = 0; k < st.cands.size(); ++k) {
    const Candidate& c = st.cands[k];
    json j = {{"name", c.name}, {"help", c.help}, {"switch", c.switches}, {"screen", screens[k].j}};
    if (c.has_strength) j["parameter"] = c.strength.key;
    if (screens[k].ok && screens[k].j["survived"].get<bool>()) {
      fits[k] = refit(st, c, screens[k], av_model, av.chi2, bic_av, conf, interval);
      json fj = fits[k].j;
      if (fits[k].ok) {
        const auto ph = st.eval->predict({fits[k].model}, st.held);
        if (!ph[0]) {
          fj["message"] = "cannot decide for this candidate, because its held-out simulations "
                          "failed: " +
                          st.eval->last_failure();
          fits[k].ok = false;
        } else {
          const auto rh = Evaluator::residuals(*ph[0], st.held);
          std::vector<double> d(rh.size());
          for (std::size_t i = 0; i < rh.size(); ++i)
            d[i] = r_av_held[i] * r_av_held[i] - rh[i] * rh[i];
          // The held-out error is chi2 over the held-out points; its own uncertainty is the
          // scatter it would have if the model were right, sqrt(2 n) (chi-square variance), so
          // a gain counts when it exceeds gain_sigmas of that. The paired standard error of
          // the per-point gain is reported beside it (heavy-tailed when the avatar is far off).
          const MeanSe g = mean_se(d);
          const double n_h = static_cast<double>(rh.size());
          const double total_gain = g.mean * n_h, total_sd = std::sqrt(2.0 * n_h);
          heldout_gain[k] = g.mean;
          const bool c_held = total_gain > k_sig * total_sd;
          fj["heldout_chi2_before"] = sum_squares(r_av_held);
          fj["heldout_chi2_after"] = sum_squares(rh);
          fj["heldout_chi2_gain"] = total_gain;
          fj["heldout_chi2_sd"] = total_sd;
          const bool c_bic = fits[k].bic < bic_av;
          const bool c_nest = fits[k].excludes_nesting;
          accepted[k] = c_held && c_bic && c_nest;
          fj["heldout_gain"] = g.mean;
          fj["heldout_gain_se"] = g.se;
          (void)g;
          fj["heldout_mean_sq_before"] = sum_squares(r_av_held) / rh.size();
          fj["heldout_mean_sq_after"] = sum_squares(rh) / rh.size();
          j["criteria"] = {
              {"heldout_gain", c_held}, {"bic", c_bic}, {"interval_excludes_nesting", c_nest}};
        }
      }
      j["fit"] = fj;
    }
    j["accepted"] = accepted[k];
    jc.push_back(j);
    if (j.contains("fit"))
      st.say(fmt::format("fit {}: {}", c.name,
                         accepted[k]
                             ? "accepted"
                             : (fits[k].ok ? "rejected by the held-out data, BIC or its interval"
                                           : j["fit"].value("message", "failed"))));
  }
  doc["candidates"] = jc;

  // 4. The answer.
  std::size_t best = st.cands.size();
  for (std::size_t k = 0; k < st.cands.size(); ++k)
    if (accepted[k] && (best == st.cands.size() || heldout_gain[k] > heldout_gain[best])) best = k;
  // A partner whose signature is parallel to the best's (screening) and whose held-out gain is
  // the best's within the held-out chi2's own scatter cannot be told apart on these data.
  std::vector<std::string> with;
  std::vector<std::size_t> with_index;
  if (best < st.cands.size()) {
    const double sd = std::sqrt(2.0 * static_cast<double>(st.held.size()));
    for (const auto& p : confounded) {
      const std::string a = p["a"], b = p["b"];
      const std::string other = a == st.cands[best].name ? b : (b == st.cands[best].name ? a : "");
      if (other.empty()) continue;
      for (std::size_t k = 0; k < st.cands.size(); ++k)
        if (st.cands[k].name == other && fits[k].ok && std::isfinite(heldout_gain[k]) &&
            std::fabs(heldout_gain[best] - heldout_gain[k]) * st.held.size() < k_sig * sd) {
          with.push_back(other);
          with_index.push_back(k);
        }
    }
  }
  Model chosen = av_model;
  if (best == st.cands.size()) {
    doc["answer"] = misfit_significant ? "unexplained" : "no_extension_justified";
    doc["cause"] = nullptr;
    doc["summary"] = misfit_significant
                         ? fmt::format("unexplained: the misfit is significant (chi2/dof = {:.3g}, "
                                       "p = {:.2g}) but no candidate of the catalogue removes it",
                                       chi2_all / dof, p_misfit)
                         : fmt::format("no extension justified: the misfit is consistent with the "
                                       "noise (chi2/dof = {:.3g}, p = {:.2g}) and no candidate "
                                       "passes the held-out, BIC and nesting tests",
                                       chi2_all / dof, p_misfit);
  } else {
    const Candidate& c = st.cands[best];
    chosen = fits[best].model;
    doc["cause"] = c.name;
    if (!with.empty()) {
      doc["answer"] = "confounded";
      doc["confounded_with"] = with;
      const std::size_t other = with_index[0];
      st.say("separating " + c.name + " from " + with[0] + ": probing conditions");
      const json sep = separating_measurement(
          st, fits[best], fits[other], static_cast<int>(cfg.integer("diagnose", "probe_points")),
          cfg.real("diagnose", "probe_extend"), extra_probe);
      doc["separating_measurement"] = sep;
      std::string sep_text = "no probed condition separates them; another experiment is needed";
      if (!sep.is_null() && sep.value("separates", false))
        sep_text = fmt::format(
            "measure {} at {} = {:.4g} (SI): {} predicts {:.4g}, {} {:.4g} "
            "({:.1f} sigma apart, the fits' own spread included)",
            sep["column"].get<std::string>(), sep["condition"].get<std::string>(),
            sep["value_si"].get<double>(), c.name, sep["prediction_a"].get<double>(), with[0],
            sep["prediction_b"].get<double>(), sep["difference_in_sigmas"].get<double>());
      doc["summary"] = fmt::format("confounded: {} and {} explain the misfit equally (signatures "
                                   "parallel on these data); {}",
                                   c.name, fmt::join(with, ", "), sep_text);
    } else {
      doc["answer"] = "named";
      doc["summary"] =
          c.has_strength
              ? fmt::format("{}: strength {:.4g} (sets {}{}; interval {:.4g} to {:.4g}, nesting "
                            "{:.4g}); held-out error falls by {:.3g} per point",
                            c.name, fits[best].model.strength, c.strength.key,
                            c.strength.inverse ? " = 1/strength" : "", fits[best].lo, fits[best].hi,
                            c.nesting, heldout_gain[best])
              : fmt::format("{}: switched on; held-out error falls by {:.3g} per point", c.name,
                            heldout_gain[best]);
    }
  }

  // 5. Residuals before and after, and the extended avatar.
  const auto chosen_pred = st.eval->predict({chosen}, st.pts);
  std::vector<ResidualRow> rows;
  const auto& ap = *av_all_pred[0];
  for (std::size_t i = 0; i < st.pts.size(); ++i) {
    const Point& p = st.pts[i];
    const BoundData& bd = st.data[p.ds];
    ResidualRow r;
    r.data = bd.name;
    r.column = bd.compare[p.cmp].column;
    r.conditions = conditions_text(bd, p.row);
    r.first_condition = bd.conditions.empty() ? static_cast<double>(p.row)
                                              : bd.data.rows[p.row][bd.conditions[0].index];
    r.row = p.row;
    r.held_out = p.held_out;
    r.measured = p.y;
    r.sigma = p.sigma;
    r.avatar = ap[i].mean;
    r.avatar_residual = r_av[i];
    if (chosen_pred[0]) {
      r.extended = (*chosen_pred[0])[i].mean;
      r.extended_residual = Evaluator::residuals(*chosen_pred[0], st.pts)[i];
    }
    rows.push_back(r);
  }
  if (st.root) write_residuals_csv(dir / "residuals.csv", rows);
  if (best < st.cands.size()) {
    Replacements rep;
    auto put = [&](const std::string& kv, const std::string& note) {
      const auto eq = kv.find('=');
      const std::string key = kv.substr(0, eq);
      const auto dot = key.rfind('.');
      rep[key.substr(0, dot)][key.substr(dot + 1)] = kv.substr(eq + 1) + note;
    };
    for (std::size_t k = 0; k < st.phi.size(); ++k) put(st.phi[k].override_for(chosen.phi[k]), "");
    for (const auto& o : st.cands[best].overrides(chosen.strength)) put(o, "");
    const config::Config base =
        config::load(st.data[0].config_path, {}, &scenarios::schema_of, ctx.comm);
    std::vector<std::string> notes = {"Extended avatar written by pstac diagnose (" +
                                          doc["summary"].get<std::string>() + ")",
                                      "Base: " + st.data[0].config_path};
    for (const auto& [section, keys] : rep)
      if (section.rfind("material.", 0) != 0 && section.rfind("contact.", 0) != 0)
        for (const auto& [key, value] : keys)
          notes.push_back("also set in the scenario config: [" + section + "] " + key + " = " +
                          value);
    const std::filesystem::path avatar = dir / cfg.string("diagnose", "avatar");
    if (st.root) io::write_text_atomic(avatar, avatar_ini({&base}, rep, notes));
    doc["extended_avatar"] = avatar.string();
  } else if (st.root) {
    // No extension: an avatar file left by an earlier run of this study would mislead.
    std::filesystem::remove(dir / cfg.string("diagnose", "avatar"));
  }
  doc["heldout"] = {
      {"mean_sq_before", sum_squares(r_av_held) / st.held.size()},
      {"mean_sq_after", best < st.cands.size()
                            ? sum_squares(r_av_held) / st.held.size() - heldout_gain[best]
                            : sum_squares(r_av_held) / st.held.size()}};
  return finish(0);
}

} // namespace

const config::Schema& diagnosis_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

int diagnosis_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  // The set-up errors (bindings, catalogue, too few points) are raised identically on every
  // rank: printed once, every rank exits with code 2.
  try {
    return run(cfg, ctx);
  } catch (const CollectiveInputError&) {
    throw;
  } catch (const InputError& e) {
    throw CollectiveInputError(e.what());
  }
}

} // namespace pstac::studies
