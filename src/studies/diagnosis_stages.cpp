#include "studies/diagnosis_stages.hpp"

#include "core/error.hpp"
#include "studies/misfit_stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <numeric>
#include <random>

namespace pstac::studies {

using nlohmann::json;

void Study::say(const std::string& line) const {
  if (root && !ctx.quiet) {
    std::printf("pstac: diagnose: %s\n", line.c_str());
    std::fflush(stdout);
  }
}

Model Study::model_at(const std::vector<double>& u, const Candidate* c, double fixed_strength,
                      bool strength_free) const {
  Model m;
  m.cand = c;
  for (std::size_t k = 0; k < in.phi.size(); ++k) m.phi.push_back(in.phi[k].from_unit(u[k]));
  if (c && c->has_strength)
    m.strength = strength_free ? c->strength.from_unit(u[in.phi.size()]) : fixed_strength;
  return m;
}

BatchResiduals Study::residuals_fn(const Candidate* c, double fixed_strength, bool strength_free,
                                   const std::vector<Point>& on) {
  return [this, c, fixed_strength, strength_free, &on](const std::vector<std::vector<double>>& us) {
    std::vector<Model> ms;
    for (const auto& u : us) ms.push_back(model_at(u, c, fixed_strength, strength_free));
    const auto preds = eval->predict(ms, on);
    std::vector<std::vector<double>> out(us.size());
    for (std::size_t k = 0; k < us.size(); ++k)
      if (preds[k]) out[k] = Evaluator::residuals(*preds[k], on);
    return out;
  };
}

std::vector<double> Study::unit_phi(const std::vector<double>& values) const {
  std::vector<double> u;
  for (std::size_t k = 0; k < in.phi.size(); ++k) u.push_back(in.phi[k].to_unit(values[k]));
  return u;
}

json params_json(const Study& st, const Model& m) {
  json j = json::object();
  for (std::size_t k = 0; k < st.in.phi.size(); ++k) j[st.in.phi[k].key] = m.phi[k];
  return j;
}

namespace {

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

std::string conditions_text(const BoundData& d, std::size_t row) {
  std::string s;
  for (const auto& c : d.conditions)
    s += fmt::format("{}{}={:.6g}", s.empty() ? "" : ";", c.key,
                     c.factor * d.data.rows[row][c.index]);
  return s;
}

// Pattern of the residuals against each condition: trend and magnitude correlations.
json misfit_patterns(const Study& st, const std::vector<double>& r, double alpha, int perms) {
  json list = json::array();
  std::uint64_t seed = 12345;
  for (std::size_t d = 0; d < st.in.data.size(); ++d) {
    const BoundData& bd = st.in.data[d];
    for (std::size_t c = 0; c < bd.compare.size(); ++c) {
      for (const ConditionBinding* pc : distinct_conditions(bd.conditions)) {
        const ConditionBinding& cond = *pc;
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
        list.push_back(j);
      }
    }
  }
  // Bonferroni over the pattern tests made (two per varying condition and column).
  const double tests = 2.0 * static_cast<double>(list.size());
  for (auto& j : list)
    j["significant"] =
        std::min(j["trend_p"].get<double>(), j["magnitude_p"].get<double>()) * tests < alpha;
  return list;
}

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
    const std::size_t p_phi = av.jac.size() == rk.size() * st.in.phi.size() ? st.in.phi.size() : 0;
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
  const double k = static_cast<double>(st.in.phi.size() + (c.has_strength ? 1 : 0));
  out.bic = r.chi2 + k * std::log(n);
  out.lr = chi2_av - r.chi2;
  out.j["params"] = params_json(st, out.model);
  out.j["chi2_train"] = r.chi2;
  out.j["bic"] = out.bic;
  out.j["bic_avatar"] = bic_av;
  out.j["likelihood_ratio"] = out.lr;
  // A switch adds no parameter: its likelihood ratio has no chi2(1) reference.
  if (c.has_strength) out.j["likelihood_ratio_p"] = chi2_p_value(std::max(out.lr, 0.0), 1.0);
  out.j["fit_evaluations"] = r.evaluations;
  if (!c.has_strength) return out;
  const double s_hat = out.model.strength;
  out.j["strength"] = s_hat;
  out.j["strength_key"] = c.strength.key;
  out.j["nesting"] = c.nesting;
  out.j["range"] = {c.strength.lo, c.strength.hi};
  const double q = chi2_quantile_upper(1.0 - conf, 1.0);
  const std::vector<double> u_phi(r.u.begin(), r.u.begin() + static_cast<long>(st.in.phi.size()));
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

} // namespace

namespace {

// A fit and the same fit at the ends of its strength interval (the avatar parameters kept):
// the spread of those predictions is the fit's own uncertainty at a probe.
std::vector<Model> with_interval_ends(const Fit& f) {
  std::vector<Model> ms = {f.model};
  if (f.model.cand && f.model.cand->has_strength)
    for (double end : {f.lo, f.hi}) {
      Model m = f.model;
      m.strength = end;
      ms.push_back(m);
    }
  return ms;
}

double spread(const std::vector<std::optional<std::vector<double>>>& preds, std::size_t first,
              std::size_t count, std::size_t o) {
  double s = 0.0;
  for (std::size_t k = first + 1; k < first + count; ++k)
    if (preds[k]) s = std::max(s, std::fabs((*preds[k])[o] - (*preds[first])[o]));
  return s;
}

} // namespace

json separating_measurement(Study& st, const Fit& fa, const Fit& fb) {
  const std::vector<Model> ma = with_interval_ends(fa), mb = with_interval_ends(fb);
  std::vector<Model> models = ma;
  models.insert(models.end(), mb.begin(), mb.end());
  json best;
  double best_score = -1;
  for (std::size_t d = 0; d < st.in.data.size(); ++d) {
    const BoundData& bd = st.in.data[d];
    std::vector<std::string> outs;
    std::vector<double> sig; // median measured scatter of each compared column
    for (const auto& cmp : bd.compare) {
      outs.push_back(cmp.output);
      std::vector<double> s;
      for (const auto& row : bd.data.rows) s.push_back(row[cmp.sigma_index]);
      std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
      sig.push_back(s[s.size() / 2]);
    }
    // Probes: each measured condition beyond its range, then the extra keys, the other
    // conditions at the middle row's values.
    struct Probe {
      std::string key, label; // key: an extra probe key; empty for a measured condition column
      int column;             // the measured condition column probed (-1: an extra key)
      double value;           // the column's value (conditions) or the key's value (SI)
    };
    std::vector<Probe> probes;
    auto add_range = [&](const std::string& key, const std::string& label, int column, double lo,
                         double hi) {
      for (int k = 0; k < st.in.probe_points; ++k)
        probes.push_back(
            {key, label, column, lo + (hi - lo) * k / std::max(1, st.in.probe_points - 1)});
    };
    for (const ConditionBinding* pc : distinct_conditions(bd.conditions)) {
      const ConditionBinding& c = *pc;
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& row : bd.data.rows) {
        lo = std::min(lo, row[c.index]);
        hi = std::max(hi, row[c.index]);
      }
      const double span = hi > lo ? hi - lo : std::max(std::fabs(lo), 1e-12);
      // Within every key the column sets (each scaled by its factor).
      double kmin = -INFINITY, kmax = INFINITY;
      for (const auto& o : bd.conditions)
        if (o.index == c.index) {
          const config::KeySpec& k = require_key(bd.scenario, o.key, "probe");
          kmin = std::max(kmin, k.min / o.factor);
          kmax = std::min(kmax, k.max / o.factor);
        }
      add_range("", c.column, c.index, std::max(kmin, lo - st.in.probe_extend * span),
                std::min(kmax, hi + st.in.probe_extend * span));
    }
    for (const auto& e : st.in.probe) add_range(e.key, e.key, -1, e.lo, e.hi);
    const std::size_t mid = bd.rows() / 2;
    std::vector<std::vector<std::string>> conditions;
    for (const Probe& pr : probes) {
      std::vector<std::string> cond;
      for (const auto& c : bd.conditions)
        if (c.key != pr.key)
          cond.push_back(
              condition_override(c, c.index == pr.column ? pr.value : bd.data.rows[mid][c.index]));
      if (pr.column < 0) cond.push_back(fmt::format("{}={:.17g}", pr.key, pr.value));
      conditions.push_back(cond);
    }
    // One farm call for every model at every probe.
    const auto preds = st.eval->predict_at(models, static_cast<int>(d), conditions, outs);
    for (std::size_t q = 0; q < probes.size(); ++q) {
      const auto& pq = preds[q];
      const std::size_t ia = 0, ib = ma.size();
      if (!pq[ia] || !pq[ib]) continue;
      for (std::size_t o = 0; o < outs.size(); ++o) {
        const double sa = spread(pq, ia, ma.size(), o), sb = spread(pq, ib, mb.size(), o);
        const double score =
            std::fabs((*pq[ia])[o] - (*pq[ib])[o]) / std::sqrt(sig[o] * sig[o] + sa * sa + sb * sb);
        if (score > best_score) {
          best_score = score;
          best = {{"data", bd.name},
                  {"condition", probes[q].label},
                  {"key", probes[q].key},
                  {"value_si", probes[q].value},
                  {"output", outs[o]},
                  {"column", bd.compare[o].column},
                  {"prediction_a", (*pq[ia])[o]},
                  {"prediction_b", (*pq[ib])[o]},
                  {"spread_a", sa},
                  {"spread_b", sb},
                  {"difference_in_sigmas", score}};
        }
      }
    }
  }
  if (best_score >= 0) best["separates"] = best_score >= 2.0;
  return best;
}

void split_points(Study& st, std::uint64_t seed, const std::string& where) {
  std::mt19937_64 rng(seed); // every rank draws the same split
  for (std::size_t d = 0; d < st.in.data.size(); ++d) {
    const BoundData& bd = st.in.data[d];
    // Held-out rows spread over the range of the first condition: every (1/holdout)-th row in
    // that condition's order from a seeded offset, so that an effect living in one part of
    // the range is not held out by chance alone (nor never held out).
    std::vector<std::size_t> order(bd.rows());
    std::iota(order.begin(), order.end(), 0);
    if (!bd.conditions.empty())
      std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) {
        return bd.data.rows[a][bd.conditions[0].index] < bd.data.rows[b][bd.conditions[0].index];
      });
    const auto n_held = static_cast<std::size_t>(std::lround(st.in.holdout * bd.rows()));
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
  const std::size_t n_fit = st.in.phi.size() + 1;
  if (st.in.holdout == 0.0) {
    // Nothing held out: the fits need as many points as parameters (avatar's and strength).
    if (st.train.size() < n_fit)
      throw InputError(fmt::format("{}: cannot decide, because there are {} points and a "
                                   "candidate's fit has {} parameters",
                                   where, st.train.size(), n_fit));
    return;
  }
  if (st.held.size() < 3 || st.train.size() < n_fit + 2)
    throw InputError(fmt::format("{}: cannot decide, because there are too few measurements to "
                                 "hold any out: {} points ({} training, {} held out); the fits "
                                 "need at least {} training points and the judgement 3 held-out "
                                 "ones (add rows or change [diagnose] holdout)",
                                 where, st.pts.size(), st.train.size(), st.held.size(), n_fit + 2));
}

std::string fit_avatar(Study& st, json& misfit) {
  // The avatar as given: its parameters from the first data set's config.
  const config::Config& base = st.in.data[0].base;
  for (const auto& p : st.in.phi) {
    const auto dot = p.key.rfind('.');
    const double v = base.real(p.key.substr(0, dot), p.key.substr(dot + 1));
    st.given.phi.push_back(std::clamp(p.inverse ? 1.0 / v : v, p.lo, p.hi));
  }
  const auto given_pred = st.eval->predict({st.given}, st.pts);
  if (!given_pred[0]) return "the avatar's own simulations fail: " + st.eval->last_failure();
  const double chi2_given = sum_squares(Evaluator::residuals(*given_pred[0], st.pts));
  st.say(fmt::format("avatar as given: chi2 = {:.4g} on {} points", chi2_given, st.pts.size()));
  // Its own parameters refitted on the training points.
  st.av = least_squares(st.residuals_fn(nullptr, 0.0, false, st.train), st.unit_phi(st.given.phi),
                        st.lsq);
  if (!st.av.ok) return "the avatar's refit fails: " + st.eval->last_failure();
  st.av_model = st.model_at(st.av.u, nullptr, 0.0, false);
  const auto all = st.eval->predict({st.av_model}, st.pts);
  if (!all[0]) return "the refitted avatar's simulations fail: " + st.eval->last_failure();
  st.av_all = *all[0];
  st.r_av = Evaluator::residuals(st.av_all, st.pts);
  std::vector<double> r_held;
  for (std::size_t i = 0; i < st.pts.size(); ++i)
    if (st.pts[i].held_out) r_held.push_back(st.r_av[i]);
  st.r_av_held = r_held;
  st.chi2_all = sum_squares(st.r_av);
  st.dof = static_cast<double>(st.pts.size() - st.in.phi.size());
  st.p_misfit = chi2_p_value(st.chi2_all, st.dof);
  st.misfit_significant = st.p_misfit < st.in.alpha;
  st.bic_av = st.av.chi2 + static_cast<double>(st.in.phi.size()) *
                               std::log(static_cast<double>(st.train.size()));
  misfit["avatar_as_given"] = {{"params", params_json(st, st.given)},
                               {"chi2", chi2_given},
                               {"chi2_per_dof", chi2_given / st.pts.size()},
                               {"p_value", chi2_p_value(chi2_given, st.pts.size())}};
  misfit["refit"] = params_json(st, st.av_model);
  misfit["chi2"] = st.chi2_all;
  misfit["dof"] = st.dof;
  misfit["chi2_per_dof"] = st.chi2_all / st.dof;
  misfit["p_value"] = st.p_misfit;
  misfit["significant"] = st.misfit_significant;
  misfit["chi2_train"] = st.av.chi2;
  misfit["patterns"] = misfit_patterns(st, st.r_av, st.in.alpha, st.in.permutations);
  st.say(fmt::format("avatar refitted: chi2/dof = {:.3g} (p = {:.3g}): {}", st.chi2_all / st.dof,
                     st.p_misfit,
                     st.misfit_significant ? "a significant misfit" : "consistent with the noise"));
  return {};
}

void screen_candidates(Study& st) {
  const double q1 = chi2_quantile_upper(st.in.alpha, 1.0);
  for (const Candidate& c : st.in.cands) {
    st.screens.push_back(screen(st, c, st.av.r, st.av, st.av_model, st.in.fractions, q1));
    st.say(fmt::format("screen {}: {}", c.name, st.screens.back().j.value("message", "")));
  }
  // Signatures live in the training residuals with the avatar's own directions projected
  // out: with fewer than 2 free directions any two are parallel, which says nothing.
  const long free_directions =
      static_cast<long>(st.av.r.size()) - static_cast<long>(st.in.phi.size());
  if (free_directions < 2) {
    st.say(fmt::format("signatures not compared: {} training points less {} refitted "
                       "parameter(s) leave {} direction(s), where any two signatures are parallel",
                       st.av.r.size(), st.in.phi.size(), std::max(0L, free_directions)));
    return;
  }
  for (std::size_t a = 0; a < st.in.cands.size(); ++a)
    for (std::size_t b = a + 1; b < st.in.cands.size(); ++b) {
      if (!st.screens[a].survived() || !st.screens[b].survived()) continue;
      const double cs = cosine(st.screens[a].signature, st.screens[b].signature);
      if (std::fabs(cs) > st.in.confounding)
        st.confounded.push_back(
            {{"a", st.in.cands[a].name}, {"b", st.in.cands[b].name}, {"cosine", cs}});
    }
}

namespace {

// The held-out judgement of one fitted candidate: the held-out error is chi2 over the
// held-out points; its own uncertainty is the scatter it would have if the model were right,
// sqrt(2 n) (chi-square variance), so a gain counts when it exceeds gain_sigmas of that.
// The paired standard error of the per-point gain is reported beside it (heavy-tailed when
// the avatar is far off).
void judge_one(Study& st, std::size_t k, json& j) {
  Fit& f = st.fits[k];
  json& fj = j["fit"];
  const auto ph = st.eval->predict({f.model}, st.held);
  if (!ph[0]) {
    fj["message"] = "cannot decide for this candidate, because its held-out simulations "
                    "failed: " +
                    st.eval->last_failure();
    f.ok = false;
    return;
  }
  const auto rh = Evaluator::residuals(*ph[0], st.held);
  std::vector<double> d(rh.size());
  for (std::size_t i = 0; i < rh.size(); ++i)
    d[i] = st.r_av_held[i] * st.r_av_held[i] - rh[i] * rh[i];
  const MeanSe g = mean_se(d);
  const double n_h = static_cast<double>(rh.size());
  const double total_gain = g.mean * n_h, total_sd = std::sqrt(2.0 * n_h);
  st.heldout_gain[k] = g.mean;
  const bool c_held = total_gain > st.in.gain_sigmas * total_sd;
  const bool c_bic = f.bic < st.bic_av;
  const bool c_nest = f.excludes_nesting;
  st.accepted[k] = c_held && c_bic && c_nest;
  fj["heldout_chi2_before"] = sum_squares(st.r_av_held);
  fj["heldout_chi2_after"] = sum_squares(rh);
  fj["heldout_chi2_gain"] = total_gain;
  fj["heldout_chi2_sd"] = total_sd;
  fj["heldout_gain"] = g.mean;
  fj["heldout_gain_se"] = g.se;
  fj["heldout_mean_sq_before"] = sum_squares(st.r_av_held) / n_h;
  fj["heldout_mean_sq_after"] = sum_squares(rh) / n_h;
  j["criteria"] = {{"heldout_gain", c_held}, {"bic", c_bic}, {"interval_excludes_nesting", c_nest}};
}

// Without held-out points (holdout = 0) a candidate can only be said to meet the data or not:
// its training chi2 against the chi-square of max(1, n - p) degrees of freedom at the
// significance level (p counts the avatar's parameters and the strength).
void meets_data(Study& st, std::size_t k, json& j) {
  const Fit& f = st.fits[k];
  const double n_par =
      static_cast<double>(st.in.phi.size() + (st.in.cands[k].has_strength ? 1 : 0));
  const double dof = std::max(1.0, static_cast<double>(st.train.size()) - n_par);
  const double p = chi2_p_value(f.chi2, dof);
  j["fit"]["meets_data"] = p >= st.in.alpha;
  j["fit"]["meets_data_dof"] = dof;
  j["fit"]["meets_data_p"] = p;
  j["fit"]["meets_data_limit"] = chi2_quantile_upper(st.in.alpha, dof);
}

} // namespace

json judge_candidates(Study& st) {
  const std::size_t n = st.in.cands.size();
  st.fits.assign(n, Fit{});
  st.heldout_gain.assign(n, -INFINITY);
  st.accepted.assign(n, false);
  json list = json::array();
  for (std::size_t k = 0; k < n; ++k) {
    const Candidate& c = st.in.cands[k];
    json j = {
        {"name", c.name}, {"help", c.help}, {"switch", c.switches}, {"screen", st.screens[k].j}};
    if (c.has_strength) j["parameter"] = c.strength.key;
    if (st.screens[k].survived()) {
      st.fits[k] = refit(st, c, st.screens[k], st.av_model, st.av.chi2, st.bic_av, st.in.confidence,
                         st.in.interval);
      j["fit"] = st.fits[k].j;
      if (st.fits[k].ok && !st.held.empty()) judge_one(st, k, j);
      if (st.fits[k].ok && st.held.empty()) meets_data(st, k, j);
      const char* verdict = st.held.empty() ? (j["fit"].value("meets_data", false)
                                                   ? "meets the data (nothing held out to judge)"
                                                   : "does not meet the data")
                                            : "rejected by the held-out data, BIC or its interval";
      st.say(fmt::format("fit {}: {}", c.name,
                         st.accepted[k]  ? "accepted"
                         : st.fits[k].ok ? verdict
                                         : j["fit"].value("message", "failed")));
    }
    j["accepted"] = st.accepted[k];
    list.push_back(j);
  }
  return list;
}

std::vector<ResidualRow> residual_rows(const Study& st,
                                       const std::optional<std::vector<Prediction>>& chosen) {
  const std::vector<double> r_chosen =
      chosen ? Evaluator::residuals(*chosen, st.pts) : std::vector<double>{};
  std::vector<ResidualRow> rows;
  for (std::size_t i = 0; i < st.pts.size(); ++i) {
    const Point& p = st.pts[i];
    const BoundData& bd = st.in.data[p.ds];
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
    r.avatar = st.av_all[i].mean;
    r.avatar_residual = st.r_av[i];
    // NaN, not 0, where the answer's model gave no value.
    r.extended = chosen ? (*chosen)[i].mean : std::nan("");
    r.extended_residual = chosen ? r_chosen[i] : std::nan("");
    rows.push_back(r);
  }
  return rows;
}

} // namespace pstac::studies
