// Study "diagnose" (docs/diagnosis.md). Given measured series bound to scenarios, the avatar's
// refittable parameters and a catalogue of candidate extensions (each nesting the avatar at
// one strength), it runs these phases (diagnosis_stages.hpp):
//   1. split the rows into training and held-out parts,
//   2. refit the avatar's own parameters on the training part and report the misfit,
//   3. screen each candidate by its signature; nearly parallel signatures are confounded,
//   4. refit each survivor and judge it: the held-out chi2 must fall by more than
//      gain_sigmas times sqrt(2 n_heldout), BIC must agree and the interval exclude nesting,
//   5. answer: a named cause, "confounded" (with the measurement that would separate them),
//      "no extension justified" or "unexplained"; never a forced pick,
//   6. write the report, the residuals before and after, and the extended avatar.
#include "studies/diagnosis.hpp"

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/summary_json.hpp"
#include "studies/avatar.hpp"
#include "studies/diagnosis_config.hpp"
#include "studies/diagnosis_report.hpp"
#include "studies/diagnosis_stages.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>

namespace pstac::studies {

namespace {

using nlohmann::json;

json data_json(const Study& st) {
  json list = json::array();
  for (const auto& d : st.in.data) {
    json cols = json::array(), conds = json::array();
    for (const auto& c : d.compare)
      cols.push_back(
          {{"column", c.column}, {"output", c.output}, {"unit", d.data.columns[c.index].unit}});
    for (const auto& c : d.conditions)
      conds.push_back({{"column", c.column},
                       {"key", c.key},
                       {"factor", c.factor},
                       {"unit", d.data.columns[c.index].unit}});
    list.push_back({{"name", d.name},
                    {"file", d.data.source_file},
                    {"config", d.config_path},
                    {"scenario", d.scenario},
                    {"rows", d.rows()},
                    {"compare", cols},
                    {"conditions", conds},
                    {"replicates", d.replicates},
                    {"source", d.data.meta.count("source") ? d.data.meta.at("source") : ""}});
  }
  return list;
}

// Candidates the best cannot be told apart from: a held-out gain equal to the best's within
// the held-out chi2's own scatter, for a candidate with a parallel signature (screening) or
// one accepted too (both pass every test and predict the held-out points equally well:
// choosing between them would be a forced pick).
std::vector<std::size_t> confounded_with(const Study& st, std::size_t best) {
  std::vector<std::size_t> with;
  const double sd = std::sqrt(2.0 * static_cast<double>(st.held.size()));
  const std::string name = st.in.cands[best].name;
  auto parallel = [&](std::size_t k) {
    for (const auto& p : st.confounded)
      if ((p["a"] == name && p["b"] == st.in.cands[k].name) ||
          (p["b"] == name && p["a"] == st.in.cands[k].name))
        return true;
    return false;
  };
  for (std::size_t k = 0; k < st.in.cands.size(); ++k)
    if (k != best && st.fits[k].ok && std::isfinite(st.heldout_gain[k]) &&
        (parallel(k) || st.accepted[k]) &&
        std::fabs(st.heldout_gain[best] - st.heldout_gain[k]) * st.held.size() <
            st.in.gain_sigmas * sd)
      with.push_back(k);
  return with;
}

// Among the best and the candidates it is confounded with by held-out gain, the one whose BIC
// is lower than every other's by more than bic_decisive (the training points tell them apart
// although the held-out ones cannot); cands.size() when none is (or the rule is off). A pair
// confounded by parallel signatures is decided the same way only if both were accepted.
std::size_t bic_decides(const Study& st, std::size_t best, const std::vector<std::size_t>& with) {
  const std::size_t none = st.in.cands.size();
  if (with.empty() || st.in.bic_decisive <= 0.0) return none;
  std::vector<std::size_t> group = with;
  group.push_back(best);
  for (std::size_t k : group)
    if (!st.accepted[k]) return none;
  std::size_t low = group[0];
  for (std::size_t k : group)
    if (st.fits[k].bic < st.fits[low].bic) low = k;
  for (std::size_t k : group)
    if (k != low && st.fits[k].bic - st.fits[low].bic <= st.in.bic_decisive) return none;
  return low;
}

// Nothing held out: no cause can be named; the candidates that can meet the data are listed
// with their strengths, best fit first.
void list_explanations(const Study& st, json& doc) {
  std::vector<std::size_t> order;
  for (std::size_t k = 0; k < st.in.cands.size(); ++k)
    if (st.fits[k].ok) order.push_back(k);
  std::stable_sort(order.begin(), order.end(),
                   [&](auto a, auto b) { return st.fits[a].chi2 < st.fits[b].chi2; });
  std::vector<std::string> meet, fail;
  json list = json::array();
  for (std::size_t k : order) {
    const Candidate& c = st.in.cands[k];
    const Fit& f = st.fits[k];
    const json& fj = doc["candidates"][k]["fit"];
    const bool ok = fj.value("meets_data", false);
    std::string text = c.name;
    if (c.has_strength)
      text +=
          fmt::format(" (strength {:.4g}, interval {:.4g} to {:.4g}", f.model.strength, f.lo, f.hi);
    else
      text += " (switched on";
    text += fmt::format(", chi2 {:.3g})", f.chi2);
    (ok ? meet : fail).push_back(text);
    list.push_back({{"candidate", c.name}, {"meets_data", ok}, {"chi2_train", f.chi2}});
  }
  doc["answer"] = "cannot_decide";
  doc["cause"] = nullptr;
  doc["explanations"] = list;
  doc["summary"] = fmt::format(
      "cannot decide, because no measurement is held out ([diagnose] holdout = 0, {} points); "
      "the avatar's misfit is chi2/dof = {:.3g} (p = {:.2g}); candidates that meet the "
      "measurements: {}; candidates that do not: {}",
      st.pts.size(), st.chi2_all / st.dof, st.p_misfit,
      meet.empty() ? "none" : fmt::format("{}", fmt::join(meet, "; ")),
      fail.empty() ? "none" : fmt::format("{}", fmt::join(fail, "; ")));
}

// Fills answer, cause and summary; returns the best accepted candidate (cands.size(): none).
std::size_t decide(Study& st, json& doc) {
  const std::size_t n = st.in.cands.size();
  if (st.held.empty()) {
    list_explanations(st, doc);
    return n;
  }
  std::size_t best = n;
  for (std::size_t k = 0; k < n; ++k)
    if (st.accepted[k] && (best == n || st.heldout_gain[k] > st.heldout_gain[best])) best = k;
  if (best == n) {
    doc["answer"] = st.misfit_significant ? "unexplained" : "no_extension_justified";
    doc["cause"] = nullptr;
    doc["summary"] =
        st.misfit_significant
            ? fmt::format("unexplained: the misfit is significant (chi2/dof = {:.3g}, p = {:.2g}) "
                          "but no candidate of the catalogue removes it",
                          st.chi2_all / st.dof, st.p_misfit)
            : fmt::format("no extension justified: the misfit is consistent with the noise "
                          "(chi2/dof = {:.3g}, p = {:.2g}) and no candidate passes the held-out, "
                          "BIC and nesting tests",
                          st.chi2_all / st.dof, st.p_misfit);
    return best;
  }
  std::vector<std::size_t> with = confounded_with(st, best);
  std::string bic_note;
  if (const std::size_t pick = bic_decides(st, best, with); pick != n) {
    double margin = INFINITY;
    for (std::size_t k : with)
      if (k != pick) margin = std::min(margin, st.fits[k].bic - st.fits[pick].bic);
    if (pick != best) margin = std::min(margin, st.fits[best].bic - st.fits[pick].bic);
    std::vector<std::string> others;
    for (std::size_t k : with)
      if (k != pick) others.push_back(st.in.cands[k].name);
    if (pick != best) others.push_back(st.in.cands[best].name);
    bic_note = fmt::format(" ({} predicts the held-out points as well, but its BIC is higher by "
                           "{:.3g} or more, above bic_decisive = {:.3g})",
                           fmt::join(others, ", "), margin, st.in.bic_decisive);
    doc["decided_by_bic_over"] = others;
    best = pick;
    with.clear();
  }
  const Candidate& c = st.in.cands[best];
  const Fit& f = st.fits[best];
  doc["cause"] = c.name;
  if (with.empty()) {
    doc["answer"] = "named";
    doc["summary"] =
        c.has_strength
            ? fmt::format("{}: strength {:.4g} (sets {}{}; interval {:.4g} to {:.4g}, nesting "
                          "{:.4g}); held-out error falls by {:.3g} per point",
                          c.name, f.model.strength, c.strength.key,
                          c.strength.inverse ? " = 1/strength" : "", f.lo, f.hi, c.nesting,
                          st.heldout_gain[best])
            : fmt::format("{}: switched on; held-out error falls by {:.3g} per point", c.name,
                          st.heldout_gain[best]);
    doc["summary"] = doc["summary"].get<std::string>() + bic_note;
    return best;
  }
  std::vector<std::string> names;
  for (std::size_t k : with) names.push_back(st.in.cands[k].name);
  doc["answer"] = "confounded";
  doc["confounded_with"] = names;
  st.say("separating " + c.name + " from " + names[0] + ": probing conditions");
  const json sep = separating_measurement(st, f, st.fits[with[0]]);
  doc["separating_measurement"] = sep;
  std::string sep_text = "no probed condition separates them; another experiment is needed";
  if (!sep.is_null() && sep.value("separates", false))
    sep_text = fmt::format("measure {} at {} = {:.4g} (SI): {} predicts {:.4g}, {} {:.4g} "
                           "({:.1f} sigma apart, the fits' own spread included)",
                           sep["column"].get<std::string>(), sep["condition"].get<std::string>(),
                           sep["value_si"].get<double>(), c.name, sep["prediction_a"].get<double>(),
                           names[0], sep["prediction_b"].get<double>(),
                           sep["difference_in_sigmas"].get<double>());
  const double n_held = static_cast<double>(st.held.size());
  doc["summary"] = fmt::format(
      "confounded: {} and {} explain the misfit equally (held-out chi2 gains {:.3g} and {:.3g}, "
      "within their scatter {:.3g}); {}",
      c.name, fmt::join(names, ", "), st.heldout_gain[best] * n_held,
      st.heldout_gain[with[0]] * n_held, st.in.gain_sigmas * std::sqrt(2.0 * n_held), sep_text);
  return best;
}

// The extended avatar: the material and contact sections of the first data set's config with
// the answer's parameters and switches; keys of other sections are listed in its header.
void write_avatar(const Study& st, const Model& chosen, const std::filesystem::path& path,
                  const std::string& summary) {
  Replacements rep;
  auto put = [&](const std::string& kv) {
    const auto eq = kv.find('=');
    const std::string key = kv.substr(0, eq);
    const auto dot = key.rfind('.');
    rep[key.substr(0, dot)][key.substr(dot + 1)] = kv.substr(eq + 1);
  };
  for (std::size_t k = 0; k < st.in.phi.size(); ++k) put(st.in.phi[k].override_for(chosen.phi[k]));
  for (const auto& o : chosen.cand->overrides(chosen.strength)) put(o);
  std::vector<std::string> notes = {"Extended avatar written by pstac diagnose (" + summary + ")",
                                    "Base: " + st.in.data[0].config_path};
  for (const auto& [section, keys] : rep)
    if (section.rfind("material.", 0) != 0 && section.rfind("contact.", 0) != 0)
      for (const auto& [key, value] : keys)
        notes.push_back("also set in the scenario config: [" + section + "] " + key + " = " +
                        value);
  io::write_text_atomic(path, avatar_ini({&st.in.data[0].base}, rep, notes, "diagnosed"));
}

int run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const auto t0 = std::chrono::steady_clock::now();
  Study st(read_diagnosis_inputs(cfg, ctx.comm), ctx, rank == 0);
  split_points(st, static_cast<std::uint64_t>(cfg.integer("diagnose", "seed")), cfg.source_file());

  const std::filesystem::path dir = cfg.string("output", "dir");
  if (st.root) std::filesystem::create_directories(dir);
  MPI_Barrier(ctx.comm);
  if (st.root) io::write_text_atomic(dir / "config.ini", cfg.effective_ini());
  st.farm = std::make_unique<RunFarm>(ctx.comm,
                                      static_cast<int>(cfg.integer("diagnose", "ranks_per_run")),
                                      dir, cfg.boolean("diagnose", "resume"), ctx.quiet);
  st.eval = std::make_unique<Evaluator>(st.in.data, st.in.phi, *st.farm);
  st.lsq.fd_step = cfg.real("diagnose", "fd_step");
  st.lsq.max_iterations = static_cast<int>(cfg.integer("diagnose", "max_iterations"));
  st.say(fmt::format("{} data set(s), {} points ({} training, {} held out), {} avatar "
                     "parameter(s), {} candidate(s), {} run group(s)",
                     st.in.data.size(), st.pts.size(), st.train.size(), st.held.size(),
                     st.in.phi.size(), st.in.cands.size(), st.farm->groups()));

  json doc;
  doc["study"] = "diagnose";
  doc["data"] = data_json(st);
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
      // The answer is the study's result line: -q keeps it.
      if (!st.ctx.nested)
        std::printf("pstac: diagnose: answer: %s\n", doc.value("summary", std::string()).c_str());
      st.say("report in " + dir.string() + " (diagnosis.md, diagnosis.json, residuals.csv)");
    }
    return code;
  };

  json misfit;
  if (const std::string why = fit_avatar(st, misfit); !why.empty()) {
    doc["answer"] = "cannot_decide";
    doc["summary"] = "cannot decide, because " + why;
    return finish(1);
  }
  doc["misfit"] = misfit;
  screen_candidates(st);
  doc["confounded_pairs"] = st.confounded;
  doc["candidates"] = judge_candidates(st);
  const std::size_t best = decide(st, doc);

  const bool named = best < st.in.cands.size();
  const Model chosen = named ? st.fits[best].model : st.av_model;
  const auto chosen_pred = st.eval->predict({chosen}, st.pts);
  if (st.root) write_residuals_csv(dir / "residuals.csv", residual_rows(st, chosen_pred[0]));
  const std::filesystem::path avatar = dir / cfg.string("diagnose", "avatar");
  if (named && st.root) write_avatar(st, chosen, avatar, doc["summary"].get<std::string>());
  if (named) doc["extended_avatar"] = avatar.string();
  // No extension: an avatar file left by an earlier run of this study would mislead.
  if (!named && st.root) std::filesystem::remove(avatar);
  if (!st.held.empty()) {
    const double before = sum_squares(st.r_av_held) / st.held.size();
    doc["heldout"] = {{"mean_sq_before", before},
                      {"mean_sq_after", named ? before - st.heldout_gain[best] : before}};
  }
  return finish(0);
}

} // namespace

const config::Schema& diagnosis_schema() {
  static const config::Schema schema = make_diagnosis_schema();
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
