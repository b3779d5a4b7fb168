// Study "calibrate" (thesis §6.3): three stages, each a bracketed root search on a noisy
// response, each trial a scenario run in this process on the whole communicator:
//   1. mu_pp: VE1 (bed dropped on a sheet of fixed particles) to the target angle of repose;
//   2. mu_pv: VE2 (bed dropped on a plate of the vessel material), mu_pp fixed at stage 1's;
//   3. V_max: the virtual rheometer's cumulative flow energy to the measured one (optional).
// Replicates of a trial shift the bed sideways against the sheet by a seeded random offset,
// so they sample the pile's sensitivity to its initial lattice rather than repeat one run.
#include "studies/calibration.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/measured_data.hpp"
#include "io/summary_json.hpp"
#include "scenarios/pile.hpp"
#include "scenarios/rheometer.hpp"
#include "studies/avatar.hpp"
#include "studies/bracket_search.hpp"
#include "studies/energy_match.hpp"
#include "studies/trial_log.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <random>

namespace pstac::studies {

namespace {

using config::Dim;
using config::Type;

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "calibrate";
  s.help = "Calibration of a virtual avatar: mu_pp (VE1), mu_pv (VE2), V_max (rheometer).";
  auto& c = s.section("calibrate");
  c.help = "Stages, targets and brackets of the calibration (thesis §6.3); see README.";
  c.keys = {
      config::required(config::existing_file("ve1", "VE1 pile config (bed on a sheet of fixed "
                                                    "particles).")),
      config::required(config::existing_file("ve2", "VE2 pile config (bed on a plate of the "
                                                    "vessel material).")),
      config::existing_file("rheometer", "Rheometer config for the V_max stage (empty: skip)."),
      config::existing_file(
          "measured_energy",
          "Measured cumulative flow energy (docs/measured-data.md), V_max stage."),
      config::key("particle_material", Type::String, Dim::None, "glass",
                  "Material being calibrated."),
      config::key("wall_material", Type::String, Dim::None, "vessel", "Material of the VE2 plate."),
      config::key("blade_material", Type::String, Dim::None, "blade",
                  "Blade material (its pair's V_max follows the particle's)."),
      config::key("target_ve1", Type::Real, Dim::Angle, "21.5deg", "VE1 target angle of repose.", 0,
                  1.6),
      config::key("target_ve2", Type::Real, Dim::Angle, "21.5deg", "VE2 target angle of repose.", 0,
                  1.6),
      config::key("tolerance", Type::Real, Dim::Angle, "1deg", "Angle tolerance of stages 1 and 2.",
                  0, 1),
      config::key("mu_pp_lo", Type::Real, Dim::None, "0.1", "Bracket of mu_pp: low end.", 0, 10),
      config::key("mu_pp_hi", Type::Real, Dim::None, "0.8", "Bracket of mu_pp: high end.", 0, 10),
      config::key("mu_pv_lo", Type::Real, Dim::None, "0.1", "Bracket of mu_pv: low end.", 0, 10),
      config::key("mu_pv_hi", Type::Real, Dim::None, "1.0", "Bracket of mu_pv: high end.", 0, 10),
      config::key("mu_pp", Type::Real, Dim::None, "0",
                  "Fixed mu_pp: > 0 skips the VE1 stage (e.g. to calibrate V_max alone).", 0, 10),
      config::key("mu_pv", Type::Real, Dim::None, "0", "Fixed mu_pv: > 0 skips the VE2 stage.", 0,
                  10),
      config::key("mu_resolution", Type::Real, Dim::None, "0.005",
                  "Stop when the friction bracket is narrower (noise above tolerance).", 0, 1),
      config::key("vmax_lo", Type::Real, Dim::Velocity, "5mm/s", "Bracket of V_max: low end.", 0),
      config::key("vmax_hi", Type::Real, Dim::Velocity, "80mm/s", "Bracket of V_max: high end.", 0),
      config::key("energy_tolerance", Type::Real, Dim::None, "0.1",
                  "V_max stage: relative tolerance on the cumulative flow energy.", 0, 10),
      config::key("coupled_steps", Type::Integer, Dim::None, "3",
                  "Steps of mu_pp within VE1's tolerance when the VE2 ceiling misses its target "
                  "(0: off).",
                  0, 20),
      config::key("replicates", Type::Integer, Dim::None, "2", "Runs per trial (shifted beds).", 1,
                  100),
      config::key("max_evaluations", Type::Integer, Dim::None, "8",
                  "Trials per stage, bracket ends included.", 2, 100),
      config::key("bed", Type::String, Dim::None, "bed",
                  "[insert.NAME] of the dropped bed whose base is shifted between replicates."),
      config::key("replicate_shift", Type::Real, Dim::Length, "1mm",
                  "Largest sideways shift of the bed between replicates.", 0),
      config::key("avatar", Type::String, Dim::None, "avatar.ini",
                  "Avatar material file to write, relative to the output dir unless absolute."),
  };
  auto& out = s.section("output");
  out.help = "Where the study writes trials.csv, calibration.json, the avatar and trial runs.";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/calibrate", "Study directory.")};
  return s;
}

std::string num(double v) {
  return fmt::format("{:.6g}", v);
}

struct Study {
  Study(const config::Config& c, const scenarios::RunContext& x) : cfg(c), ctx(x) {}
  const config::Config& cfg;
  const scenarios::RunContext& ctx;
  bool root = false;
  std::filesystem::path dir;
  std::unique_ptr<TrialLog> log;
  int trial = 0;
  std::string pm, wm, bm; // particle, wall, blade material names

  config::Config load(const std::string& path, const std::vector<std::string>& overrides,
                      const std::string& scenario) const {
    config::Config c = config::load(path, overrides, &scenarios::schema_of, ctx.comm);
    if (c.scenario() != scenario)
      throw InputError(path + ": the calibration needs a '" + scenario + "' config, not '" +
                       c.scenario() + "'");
    return c;
  }

  // Sideways shift of replicate r (0: none); the same on every rank (seeded by r only).
  Vec3 shift(int r) const {
    if (r == 0) return {};
    std::mt19937_64 rng(1000003ULL * static_cast<unsigned long long>(r));
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double s = cfg.real("calibrate", "replicate_shift");
    const double a = u(rng), b = u(rng);
    return {a * s, b * s, 0.0};
  }

  // One repose trial: `replicates` pile runs of `path` with the frictions given.
  Evaluation repose_trial(const std::string& stage, const std::string& path, double mu_pp,
                          double mu_pv, double x) {
    ++trial;
    const int reps = static_cast<int>(cfg.integer("calibrate", "replicates"));
    const std::string bed = cfg.string("calibrate", "bed");
    std::vector<double> angles;
    for (int r = 0; r < reps; ++r) {
      const std::string run_dir =
          (dir / "trials" / fmt::format("{}-{:02d}-r{}", stage, trial, r)).string();
      std::vector<std::string> ov = {
          fmt::format("contact.{}.{}.friction={}", pm, pm, num(mu_pp)),
          fmt::format("contact.{}.{}.friction={}", pm, wm, num(mu_pv)),
          "output.dir=" + run_dir,
      };
      const config::Config probe = load(path, ov, "pile");
      if (!bed.empty() && r > 0) {
        if (!probe.has_section("insert." + bed))
          throw InputError(path + ": no [insert." + bed +
                           "] to shift between replicates "
                           "(set calibrate.bed)");
        const Vec3 base = probe.vec3("insert." + bed, "base") + shift(r);
        ov.push_back(
            fmt::format("insert.{}.base={}, {}, {}", bed, num(base.x), num(base.y), num(base.z)));
      }
      const config::Config c = r > 0 ? load(path, ov, "pile") : probe;
      scenarios::RunContext sub = ctx;
      sub.quiet = sub.nested = true;
      const scenarios::PileOutcome o = scenarios::pile_experiment(c, sub);
      if (!o.repose.valid)
        throw RunError(fmt::format("{} trial {} replicate {}: no pile to measure ({} settled "
                                   "particles); see {}",
                                   stage, trial, r, o.repose.particles, run_dir));
      angles.push_back(o.repose.angle_deg);
      log->row({stage, std::to_string(trial), std::to_string(r), num(mu_pp), num(mu_pv),
                num(c.real("contact." + pm + "." + pm, "v_max")), num(o.repose.angle_deg),
                num(o.repose.std_deg), "deg", std::to_string(o.repose.particles),
                fmt::format("{:.1f}", o.wall_seconds), run_dir});
    }
    Evaluation e = summarize(x, angles);
    if (root && !ctx.quiet)
      std::printf("pstac: %s trial %d: mu = %.4f -> angle %.2f +- %.2f deg (%d replicates)\n",
                  stage.c_str(), trial, x, e.mean, e.stderr_mean, reps);
    std::fflush(stdout);
    return e;
  }

  SearchResult stage(const std::string& name, double lo, double hi, double target, double tol,
                     double res, const std::function<Evaluation(double)>& eval) {
    SearchSettings s;
    s.lo = lo;
    s.hi = hi;
    s.target = target;
    s.tolerance = tol;
    s.x_resolution = res;
    s.max_evaluations = static_cast<int>(cfg.integer("calibrate", "max_evaluations"));
    if (root && !ctx.quiet)
      std::printf("pstac: stage %s: target %.4g, tolerance %.3g, bracket [%.4g, %.4g]\n",
                  name.c_str(), target, tol, lo, hi);
    SearchResult r = bracket_search(s, eval);
    if (root && !ctx.quiet)
      std::printf("pstac: stage %s %s: %s; best %.5g -> %.4g\n", name.c_str(),
                  r.converged ? "converged" : "FAILED", r.message.c_str(), r.x, r.best.mean);
    return r;
  }
};

nlohmann::json stage_json(const SearchResult& r, double target, double tol) {
  nlohmann::json j;
  j["converged"] = r.converged;
  j["value"] = r.x;
  j["response"] = r.best.mean;
  j["response_stderr"] = r.best.stderr_mean;
  j["target"] = target;
  j["tolerance"] = tol;
  j["evaluations"] = r.history.size();
  j["message"] = r.message;
  return j;
}

// Targets of the friction stages (degrees) and the search's resolution in mu.
struct Targets {
  double ve1 = 0.0, ve2 = 0.0, tol = 0.0, res = 0.0;
};

// A stage given a fixed value is not run; it counts as converged at that value.
SearchResult fixed_stage(double value) {
  SearchResult r;
  r.converged = true;
  r.x = value;
  r.message = "fixed in the study config, not calibrated";
  return r;
}

// Study directory, the effective config and the trial log (every run is a row).
void open_study(Study& st) {
  const config::Config& cfg = st.cfg;
  int rank = 0;
  MPI_Comm_rank(st.ctx.comm, &rank);
  st.root = rank == 0;
  st.dir = cfg.string("output", "dir");
  st.pm = cfg.string("calibrate", "particle_material");
  st.wm = cfg.string("calibrate", "wall_material");
  st.bm = cfg.string("calibrate", "blade_material");
  if (st.root) std::filesystem::create_directories(st.dir / "trials");
  MPI_Barrier(st.ctx.comm);
  if (st.root) io::write_text_atomic(st.dir / "config.ini", cfg.effective_ini());
  st.log = std::make_unique<TrialLog>(
      st.dir / "trials.csv",
      std::vector<std::string>{"stage", "trial", "replicate", "mu_pp", "mu_pv", "v_max [m/s]",
                               "response", "response_spread", "response_unit", "particles",
                               "wall_time [s]", "run_dir"},
      st.root);
}

// Coupled step. The VE2 angle at the top of the mu_pv bracket (a plate the beads can hardly
// slide on) is a ceiling set by mu_pp; with equal targets it lies about half a degree below
// the VE1 angle, so a mu_pp accepted near the low edge of VE1's tolerance can leave VE2
// unreachable. VE1 fixes mu_pp only to within its tolerance band, so when the ceiling misses,
// mu_pp is moved inside that band (coupled_band_search: from the accepted value up to the
// lowest mu_pp whose VE1 angle was above the band) until VE1 and the VE2 ceiling both meet
// their targets. The tolerances are not changed. Updates s1 and s2; returns the step's record
// (null when it did not run).
nlohmann::json coupled_step(Study& st, const Targets& g, const std::string& ve1,
                            const std::string& ve2, double mu_pv0, SearchResult& s1,
                            SearchResult& s2) {
  const config::Config& cfg = st.cfg;
  const double pv_hi = cfg.real("calibrate", "mu_pv_hi");
  nlohmann::json coupled_json;
  if (!(cfg.integer("calibrate", "coupled_steps") > 0 && s1.converged && !s1.history.empty() &&
        !s2.converged && s2.history.size() == 2 && s2.history[1].mean < g.ve2 - g.tol &&
        s2.history[0].mean < s2.history[1].mean))
    return coupled_json;
  Evaluation a1 = s1.best, a2 = s2.history[1]; // VE1 and VE2 ceiling at the low band end
  double mu_a = s1.x, mu_b = cfg.real("calibrate", "mu_pp_hi");
  double b1 = NAN;
  for (const Evaluation& e : s1.history)
    if (e.x > mu_a && e.mean > g.ve1 + g.tol && e.x <= mu_b) {
      mu_b = e.x;
      b1 = e.mean;
    }
  if (std::isnan(b1)) b1 = s1.history.size() > 1 ? s1.history[1].mean : g.ve1 + g.tol;
  if (st.root && !st.ctx.quiet)
    std::printf("pstac: VE2 ceiling %.2f deg at mu_pv = %.4g misses its target: moving mu_pp "
                "within VE1's band [%.4g, %.4g]\n",
                a2.mean, pv_hi, mu_a, mu_b);
  const CoupledResult c = coupled_band_search(
      g.ve1, g.ve2, g.tol, g.res, static_cast<int>(cfg.integer("calibrate", "coupled_steps")), mu_a,
      a1, a2, mu_b, b1, [&](double mu) {
        const Evaluation v1 = st.repose_trial("ve1", ve1, mu, mu_pv0, mu);
        const Evaluation v2 = st.repose_trial("ve2", ve2, mu, pv_hi, pv_hi);
        if (st.root && !st.ctx.quiet)
          std::printf("pstac: coupled step: mu_pp = %.4g -> VE1 %.2f deg, VE2 at mu_pv = %.4g "
                      "%.2f deg\n",
                      mu, v1.mean, pv_hi, v2.mean);
        return std::make_pair(v1, v2);
      });
  coupled_json["steps"] = nlohmann::json::array();
  for (const CoupledStep& k : c.steps) {
    coupled_json["steps"].push_back(
        {{"mu_pp", k.x}, {"ve1", k.r1.mean}, {"ve2", k.r2.mean}, {"aim_ve1", k.aim}});
    Evaluation e2 = k.r2;
    e2.x = pv_hi;
    s1.history.push_back(k.r1);
    s2.history.push_back(e2);
  }
  coupled_json["converged"] = c.converged;
  coupled_json["message"] = c.message;
  if (c.converged) {
    const CoupledStep& k = c.steps.back();
    s1.x = k.x;
    s1.best = k.r1;
    s1.message += fmt::format("; moved to {:.4g} within the tolerance (coupled step) so that "
                              "VE2 reaches its target",
                              k.x);
    s2.converged = true;
    s2.x = pv_hi;
    s2.best = k.r2;
    s2.best.x = pv_hi;
    s2.message += fmt::format("; coupled step: with mu_pp = {:.4g} VE2 reaches its target at "
                              "mu_pv = {:.4g}",
                              k.x, pv_hi);
  } else {
    s2.message += "; coupled step: " + c.message;
  }
  return coupled_json;
}

// Stage 3: V_max of every pair of the particle material from the rheometer's flow energy.
struct VmaxStage {
  bool asked = false; // [calibrate] rheometer given
  bool ran = false;   // run (it waits for converged friction stages)
  SearchResult result;
  double vmax = 0.0; // the calibrated value, else the base config's
  nlohmann::json json;
  std::unique_ptr<config::Config> rheometer; // its config, a source of the avatar
};

VmaxStage vmax_stage(Study& st, const std::string& rheo, double mu_pp, double mu_pv,
                     double vmax_base) {
  const config::Config& cfg = st.cfg;
  VmaxStage v;
  v.vmax = vmax_base;
  if (!cfg.has("calibrate", "measured_energy"))
    throw InputError(cfg.source_file() + ": [calibrate] rheometer needs measured_energy");
  const io::MeasuredData meas = io::read_measured_data(cfg.string("calibrate", "measured_energy"));
  const double etol = cfg.real("calibrate", "energy_tolerance");
  double target = 0.0;
  v.result = st.stage(
      "vmax", cfg.real("calibrate", "vmax_lo"), cfg.real("calibrate", "vmax_hi"), 0.0, etol, 0.0,
      [&](double vm) {
        ++st.trial;
        const std::string run_dir =
            (st.dir / "trials" / fmt::format("vmax-{:02d}-r0", st.trial)).string();
        std::vector<std::string> ov = {
            fmt::format("contact.{}.{}.friction={}", st.pm, st.pm, num(mu_pp)),
            fmt::format("contact.{}.{}.friction={}", st.pm, st.wm, num(mu_pv)),
            "output.dir=" + run_dir};
        for (const std::string& other : {st.pm, st.wm, st.bm})
          ov.push_back(fmt::format("contact.{}.{}.v_max={}", st.pm, other, num(vm)));
        const config::Config c = st.load(rheo, ov, "rheometer");
        scenarios::RunContext sub = st.ctx;
        sub.quiet = sub.nested = true;
        const scenarios::RheometerOutcome o = scenarios::rheometer_experiment(c, sub);
        const EnergyMatch m = match_energy(o, meas);
        target = m.measured;
        // The search runs on the relative misfit: 0 is the target.
        const double misfit = m.simulated / m.measured - 1.0;
        st.log->row({"vmax", std::to_string(st.trial), "0", num(mu_pp), num(mu_pv), num(vm),
                     num(m.simulated), num(m.measured), "J", std::to_string(o.height.size()),
                     fmt::format("{:.1f}", o.wall_seconds), run_dir});
        if (st.root && !st.ctx.quiet)
          std::printf("pstac: vmax trial %d: V_max = %.4g m/s -> flow energy %.4g mJ "
                      "(measured %.4g mJ at the same depth, misfit %+.1f %%)\n",
                      st.trial, vm, m.simulated * 1e3, m.measured * 1e3, 100 * misfit);
        std::fflush(stdout);
        return summarize(vm, {misfit});
      });
  v.ran = true;
  v.json = stage_json(v.result, 0.0, etol);
  v.json["measured_energy_J"] = target;
  if (v.result.converged) v.vmax = v.result.x;
  v.rheometer = std::make_unique<config::Config>(st.load(rheo, {}, "rheometer"));
  return v;
}

// The avatar (materials and pairs of the base configs with the calibrated values),
// calibration.json and the closing lines.
void write_results(Study& st, const Targets& g, const SearchResult& s1, const SearchResult& s2,
                   const VmaxStage& s3, double mu_pp, double mu_pv, const config::Config& base1,
                   const config::Config& base2, bool ok, nlohmann::json& summary) {
  const config::Config& cfg = st.cfg;
  Replacements rep;
  rep["contact." + st.pm + "." + st.pm]["friction"] = num(mu_pp);
  rep["contact." + st.pm + "." + st.wm]["friction"] = num(mu_pv);
  if (s3.ran && s3.result.converged)
    for (const std::string& other : {st.pm, st.wm, st.bm})
      rep["contact." + st.pm + "." + other]["v_max"] = fmt::format("{:.6g}mm/s", s3.vmax * 1e3);
  std::vector<const config::Config*> sources = {&base2, &base1};
  if (s3.rheometer) sources.push_back(s3.rheometer.get());
  std::vector<std::string> notes = {
      "Virtual avatar of '" + st.pm + "' written by pstac's calibration study (" +
          cfg.source_file() + ").",
      s1.history.empty()
          ? fmt::format("mu_pp = {}: fixed in the study config, not calibrated", num(mu_pp))
          : fmt::format("mu_pp = {} from VE1 ({:.2f} deg, target {:.2f} +- {:.2f} deg){}",
                        num(mu_pp), s1.best.mean, g.ve1, g.tol,
                        s1.converged ? "" : " NOT CONVERGED"),
      s2.history.empty()
          ? fmt::format("mu_pv = {}: fixed in the study config, not calibrated", num(mu_pv))
          : fmt::format("mu_pv = {} from VE2 ({:.2f} deg, target {:.2f} +- {:.2f} deg){}",
                        num(mu_pv), s2.best.mean, g.ve2, g.tol,
                        s2.converged ? "" : " NOT CONVERGED"),
      !s3.ran ? std::string(s3.asked ? "V_max not calibrated (the friction stages did not "
                                       "converge): base value kept."
                                     : "V_max not calibrated (no rheometer stage): base value "
                                       "kept.")
              : fmt::format("V_max = {:.4g} mm/s from the flow energy{}", s3.vmax * 1e3,
                            s3.result.converged ? "" : " NOT CONVERGED"),
      "Every trial: trials.csv in the study directory. Use: 'include = FILE' in a config."};
  std::filesystem::path avatar = cfg.string("calibrate", "avatar");
  if (avatar.is_relative()) avatar = st.dir / avatar;
  summary["avatar"] = avatar.string();
  summary["mu_pp"] = mu_pp;
  summary["mu_pv"] = mu_pv;
  summary["v_max_m_per_s"] = s3.vmax;
  if (!st.root) return;
  io::write_text_atomic(avatar, avatar_ini(sources, rep, notes));
  io::write_json_atomic(st.dir / "calibration.json", summary);
  if (!st.ctx.nested) {
    std::printf("pstac: calibration %s: mu_pp = %s, mu_pv = %s, V_max = %.4g mm/s\n",
                ok ? "converged" : "did NOT converge", num(mu_pp).c_str(), num(mu_pv).c_str(),
                s3.vmax * 1e3);
    std::printf("pstac: avatar %s, trials %s\n", avatar.c_str(), (st.dir / "trials.csv").c_str());
  }
  if (!st.ctx.quiet)
    std::printf("pstac: plot the trial history with: /usr/bin/python3 "
                "scripts/plot_calibration.py %s\n",
                st.dir.c_str());
}

// The phases: VE1 (mu_pp), VE2 (mu_pv), the coupled step when VE2's ceiling misses, V_max
// from the rheometer (optional), then the avatar.
int run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  Study st(cfg, ctx);
  open_study(st);
  const auto t0 = std::chrono::steady_clock::now();
  const double deg = M_PI / 180.0;
  Targets g;
  g.ve1 = cfg.real("calibrate", "target_ve1") / deg;
  g.ve2 = cfg.real("calibrate", "target_ve2") / deg;
  g.tol = cfg.real("calibrate", "tolerance") / deg;
  g.res = cfg.real("calibrate", "mu_resolution");
  const std::string ve1 = cfg.string("calibrate", "ve1"), ve2 = cfg.string("calibrate", "ve2");
  // VE1 never touches the plate material, so mu_pv there is the base config's: read it.
  const config::Config base2 = st.load(ve2, {}, "pile");
  const double mu_pv0 = base2.real("contact." + st.pm + "." + st.wm, "friction");

  SearchResult s1 =
      cfg.real("calibrate", "mu_pp") > 0.0
          ? fixed_stage(cfg.real("calibrate", "mu_pp"))
          : st.stage("ve1", cfg.real("calibrate", "mu_pp_lo"), cfg.real("calibrate", "mu_pp_hi"),
                     g.ve1, g.tol, g.res,
                     [&](double mu) { return st.repose_trial("ve1", ve1, mu, mu_pv0, mu); });
  const double mu_pp1 = s1.x;
  SearchResult s2;
  if (cfg.real("calibrate", "mu_pv") > 0.0)
    s2 = fixed_stage(cfg.real("calibrate", "mu_pv"));
  else if (s1.converged)
    s2 = st.stage("ve2", cfg.real("calibrate", "mu_pv_lo"), cfg.real("calibrate", "mu_pv_hi"),
                  g.ve2, g.tol, g.res,
                  [&](double mu) { return st.repose_trial("ve2", ve2, mu_pp1, mu, mu); });
  const nlohmann::json coupled = coupled_step(st, g, ve1, ve2, mu_pv0, s1, s2);

  nlohmann::json summary;
  summary["study"] = "calibrate";
  summary["stages"]["mu_pp"] = stage_json(s1, g.ve1, g.tol);
  summary["stages"]["mu_pv"] = stage_json(s2, g.ve2, g.tol);
  if (!coupled.is_null()) summary["stages"]["coupled"] = coupled;
  const double mu_pp = s1.x;
  const double mu_pv = s1.converged ? s2.x : mu_pv0;

  const std::string rheo =
      cfg.has("calibrate", "rheometer") ? cfg.string("calibrate", "rheometer") : "";
  const double vmax_base = base2.real("contact." + st.pm + "." + st.pm, "v_max");
  VmaxStage s3;
  s3.vmax = vmax_base;
  if (!rheo.empty() && s1.converged && s2.converged) {
    s3 = vmax_stage(st, rheo, mu_pp, mu_pv, vmax_base);
    summary["stages"]["v_max"] = s3.json;
  }
  s3.asked = !rheo.empty();
  const bool ok = s1.converged && s2.converged && (rheo.empty() || s3.result.converged);
  summary["converged"] = ok;
  summary["wall_time_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const config::Config base1 = st.load(ve1, {}, "pile");
  write_results(st, g, s1, s2, s3, mu_pp, mu_pv, base1, base2, ok, summary);
  return ok ? 0 : 3;
}

} // namespace

const config::Schema& calibration_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

int calibration_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  return run(cfg, ctx);
}

} // namespace pstac::studies
