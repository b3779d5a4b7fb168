// Study "calibrate_rock" (issue 18): the bonds' strength of a rock avatar for a target failure
// load or sigma_c in the virtual point-load test, at fixed stiffness. The core is made once per
// seed (the first point_load run writes its sample.h5); every trial tests that sample with
// the bonds' tensile and shear strengths scaled by one factor f (their ratio kept), so trials
// differ in f alone. The response (P or sigma_c) rises with f; bracket_search finds it.
#include "studies/rock_calibration.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/summary_json.hpp"
#include "scenarios/point_load.hpp"
#include "studies/bracket_search.hpp"
#include "studies/trial_log.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <mpi.h>
#include <nlohmann/json.hpp>

namespace pstac::studies {

namespace {

using config::Dim;
using config::Type;

const char* const kS = "calibrate_rock";

config::Schema make_schema() {
  config::Schema s;
  s.scenario = kS;
  s.help = "Bond strength of a bonded rock avatar for a target point load (ASTM D5731), at fixed "
           "stiffness.";
  auto& c = s.section(kS);
  c.help = "The point-load config of the avatar, the target and the search.";
  c.keys = {
      config::required(config::existing_file(
          "point_load", "Point-load config of the avatar (scenario point_load, parallel bonds).")),
      config::key("target_load", Type::Real, Dim::Force, "0",
                  "Target failure load P (give this or target_ucs).", 0.0),
      config::key("target_ucs", Type::Real, Dim::Pressure, "0",
                  "Target sigma_c = k I_s (give this or target_load).", 0.0),
      config::key("tolerance", Type::Real, Dim::None, "0.03",
                  "Relative tolerance on the response (the seeds' mean).", 1e-4, 0.5),
      config::key("factor_lo", Type::Real, Dim::None, "0",
                  "Low end of the strength factor's bracket (0: half the proportional "
                  "estimate, target / response at factor 1).",
                  0.0),
      config::key("factor_hi", Type::Real, Dim::None, "0",
                  "High end of the bracket (0: twice the proportional estimate).", 0.0),
      config::key("max_evaluations", Type::Integer, Dim::None, "8",
                  "Trials of the search, its two ends included.", 2, 100),
      config::key("seeds", Type::Integer, Dim::None, "1",
                  "Cores per trial (seeds simulation.seed, +1, ...): each is made once, the "
                  "response is their mean.",
                  1, 100),
  };
  auto& out = s.section("output");
  out.help = "Study directory: trials.csv, calibration.json, bonds.ini, point-load-avatar.ini "
             "and the runs (cores/, trials/).";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/calibrate-rock", "Directory.")};
  return s;
}

std::string num(double v) {
  return fmt::format("{:.6g}", v);
}

// The cost of a run from its summary.json (rank 0): time step, steps, wall time.
struct Cost {
  double dt = 0.0, wall = 0.0;
  long steps = 0;
};
Cost cost_of(const std::filesystem::path& run) {
  Cost c;
  std::ifstream in(run / "summary.json");
  if (!in) return c;
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) return c;
  c.dt = j.value("time_step_s", 0.0);
  c.steps = j.value("steps", 0L);
  c.wall = j.value("wall_time_s", 0.0);
  return c;
}

struct Study {
  const config::Config& cfg;
  const scenarios::RunContext& ctx;
  bool root = false;
  std::filesystem::path dir;
  std::string base; // the avatar's point-load config
  bool by_load = true;
  double target = 0.0;
  double sigma_t = 0.0, tau = 0.0;  // the avatar's strengths (factor 1)
  std::vector<std::string> samples; // per seed
  std::unique_ptr<TrialLog> log;
  int trial = 0;
  long seed0 = 0; // the avatar's [simulation] seed: core r has seed0 + r
  Cost last_cost;

  config::Config load(const std::vector<std::string>& overrides) const {
    config::Config c = config::load(base, overrides, &scenarios::schema_of, ctx.comm);
    if (c.scenario() != "point_load")
      throw InputError(cfg.where(kS, "point_load") + ": '" + base + "' is a '" + c.scenario() +
                       "' config, not point_load");
    return c;
  }

  // One point-load run; returns the response (P or sigma_c) and logs it.
  double run(const std::string& what, int r, double factor, std::vector<std::string> ov,
             const std::filesystem::path& run_dir) {
    ov.push_back(fmt::format("simulation.seed={}", seed0 + r));
    ov.push_back(fmt::format("bonds.tensile_strength={}", num(factor * sigma_t)));
    ov.push_back(fmt::format("bonds.shear_strength={}", num(factor * tau)));
    ov.push_back("output.dir=" + run_dir.string());
    const config::Config c = load(ov);
    scenarios::RunContext sub = ctx;
    sub.quiet = sub.nested = true;
    const auto t0 = std::chrono::steady_clock::now();
    const scenarios::Outputs o = scenarios::point_load_measure(c, sub);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double response = by_load ? o.at("failure_load") : o.at("ucs");
    last_cost = root ? cost_of(run_dir) : Cost{};
    log->row({what, std::to_string(trial), std::to_string(r), num(factor), num(factor * sigma_t),
              num(factor * tau), num(o.at("failure_load")), num(o.at("ucs")),
              num(o.at("platen_distance")), num(last_cost.dt), std::to_string(last_cost.steps),
              fmt::format("{:.1f}", wall), run_dir.string()});
    return response;
  }

  // A trial: every seed's sample tested at `factor`; the mean.
  Evaluation trial_at(double factor) {
    ++trial;
    std::vector<double> values;
    for (int r = 0; r < static_cast<int>(samples.size()); ++r)
      values.push_back(run("test", r, factor, {"point_load.sample=" + samples[r]},
                           dir / "trials" / fmt::format("{:02d}-seed{}", trial, r)));
    Evaluation e = summarize(factor, values);
    if (root && !ctx.quiet)
      std::printf("pstac: calibrate_rock trial %d: strength x %.4g -> %s %.4g +- %.2g (%zu "
                  "cores)\n",
                  trial, factor, by_load ? "P" : "sigma_c", e.mean, e.stderr_mean, samples.size());
    std::fflush(stdout);
    return e;
  }
};

int run_study(const config::Config& cfg, const scenarios::RunContext& ctx) {
  Study st{cfg, ctx};
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  st.root = rank == 0;
  st.dir = cfg.string("output", "dir");
  st.base = cfg.string(kS, "point_load");
  const double tl = cfg.real(kS, "target_load"), tu = cfg.real(kS, "target_ucs");
  if ((tl > 0.0) == (tu > 0.0))
    throw InputError(cfg.where(kS, "target_load") +
                     ": give exactly one of target_load and target_ucs");
  st.by_load = tl > 0.0;
  st.target = st.by_load ? tl : tu;
  const config::Config base = st.load({});
  if (base.string("bonds", "model") != "parallel")
    throw InputError(cfg.where(kS, "point_load") + ": '" + st.base +
                     "' has [bonds] model = " + base.string("bonds", "model") +
                     "; the study scales the parallel bonds' tensile and shear strengths");
  st.seed0 = static_cast<long>(base.integer("simulation", "seed"));
  st.sigma_t = base.real("bonds", "tensile_strength");
  st.tau = base.real("bonds", "shear_strength");
  if (!base.string("point_load", "sample").empty())
    throw InputError(cfg.where(kS, "point_load") + ": '" + st.base +
                     "' tests a sample file; the study makes its cores from the mould");
  if (st.root) {
    std::filesystem::create_directories(st.dir / "cores");
    std::filesystem::create_directories(st.dir / "trials");
    io::write_text_atomic(st.dir / "config.ini", cfg.effective_ini());
  }
  MPI_Barrier(ctx.comm);
  st.log = std::make_unique<TrialLog>(
      st.dir / "trials.csv",
      std::vector<std::string>{"phase", "trial", "seed", "factor", "tensile_strength [Pa]",
                               "shear_strength [Pa]", "failure_load [N]", "ucs [Pa]",
                               "platen_distance [m]", "time_step [s]", "steps", "wall_time [s]",
                               "run_dir"},
      st.root);
  // The cores: made once per seed at factor 1 (their own test is the proportional estimate).
  const int seeds = static_cast<int>(cfg.integer(kS, "seeds"));
  std::vector<double> at_one;
  Cost make_cost;
  for (int r = 0; r < seeds; ++r) {
    const std::filesystem::path run_dir = st.dir / "cores" / fmt::format("seed{}", r);
    at_one.push_back(st.run("core", r, 1.0, {}, run_dir));
    make_cost = st.last_cost;
    st.samples.push_back((run_dir / "sample.h5").string());
    if (st.root && !ctx.quiet)
      std::printf("pstac: calibrate_rock: core %d made and tested at the avatar's strength: %s "
                  "%.4g\n",
                  r, st.by_load ? "P" : "sigma_c", at_one.back());
  }
  const Evaluation one = summarize(1.0, at_one);
  if (!(one.mean > 0.0))
    throw RunError("calibrate_rock: the avatar's cores did not fail (response 0); see " +
                   (st.dir / "cores").string());
  const double estimate = st.target / one.mean;
  SearchSettings s;
  s.lo = cfg.real(kS, "factor_lo") > 0.0 ? cfg.real(kS, "factor_lo") : 0.5 * estimate;
  s.hi = cfg.real(kS, "factor_hi") > 0.0 ? cfg.real(kS, "factor_hi") : 2.0 * estimate;
  if (!(s.hi > s.lo))
    throw InputError(cfg.where(kS, "factor_hi") + ": the bracket [" + num(s.lo) + ", " + num(s.hi) +
                     "] is empty");
  s.target = st.target;
  s.tolerance = cfg.real(kS, "tolerance") * st.target;
  s.x_resolution = 1e-3 * estimate;
  s.max_evaluations = static_cast<int>(cfg.integer(kS, "max_evaluations"));
  if (st.root && !ctx.quiet)
    std::printf("pstac: calibrate_rock: target %s %.4g, proportional estimate x %.4g, bracket "
                "[%.4g, %.4g]\n",
                st.by_load ? "P" : "sigma_c", st.target, estimate, s.lo, s.hi);
  const SearchResult r = bracket_search(s, [&](double f) { return st.trial_at(f); });

  // The avatar: the calibrated strengths, to include after the rock's own file, and a
  // runnable point-load test of it.
  const double f = r.x;
  const std::string status = r.converged ? "converged" : "NOT CONVERGED";
  const std::string bonds_ini = fmt::format(
      "# Bond strengths of the rock avatar '{}' calibrated by pstac's calibrate_rock ({}): {}\n"
      "# {} {:.4g} against the target {:.4g} ({} cores; stiffness as in the avatar).\n"
      "# Include after the rock's own file.\n[bonds]\n"
      "tensile_strength = {}  # calibrated: {} x {}\nshear_strength = {}  # calibrated: {} x {}\n",
      st.base, cfg.source_file(), status, st.by_load ? "P" : "sigma_c", r.best.mean, st.target,
      seeds, num(f * st.sigma_t), num(f), num(st.sigma_t), num(f * st.tau), num(f), num(st.tau));
  const std::string test_ini = fmt::format(
      "# The point-load test of the calibrated avatar (calibrate_rock, {}).\n[run]\n"
      "scenario = point_load\ninclude = {}\ninclude = bonds.ini\n\n[output]\ndir = {}\n",
      status, std::filesystem::absolute(st.base).string(), (st.dir / "avatar-test").string());
  nlohmann::json j;
  j["converged"] = r.converged;
  j["message"] = r.message;
  j["target"] = {{st.by_load ? "failure_load_N" : "ucs_Pa", st.target},
                 {"tolerance", cfg.real(kS, "tolerance")}};
  j["factor"] = f;
  j["response"] = r.best.mean;
  // The cores' scatter: the standard error of that mean (0 with one core).
  j["response_stderr"] = r.best.stderr_mean;
  j["tensile_strength_Pa"] = f * st.sigma_t;
  j["shear_strength_Pa"] = f * st.tau;
  j["response_at_factor_1"] = one.mean;
  j["evaluations"] = r.history.size();
  j["cores"] = seeds;
  j["cost"] = {{"time_step_s", make_cost.dt},
               {"core_steps", make_cost.steps},
               {"core_wall_s", make_cost.wall},
               {"test_steps", st.last_cost.steps},
               {"test_wall_s", st.last_cost.wall},
               {"ranks", [&] {
                  int n = 1;
                  MPI_Comm_size(ctx.comm, &n);
                  return n;
                }()}};
  nlohmann::json hist = nlohmann::json::array();
  for (const Evaluation& e : r.history)
    hist.push_back({{"factor", e.x}, {"response", e.mean}, {"stderr", e.stderr_mean}});
  j["history"] = hist;
  if (st.root) {
    io::write_text_atomic(st.dir / "bonds.ini", bonds_ini);
    io::write_text_atomic(st.dir / "point-load-avatar.ini", test_ini);
    io::write_json_atomic(st.dir / "calibration.json", j);
    if (!ctx.nested)
      std::printf("pstac: calibrate_rock %s: strength x %.4g (tensile %.4g Pa, shear %.4g Pa) -> "
                  "%s %.4g, target %.4g; %zu trials; the core: dt %.3g s, %ld steps, %.1f s "
                  "wall\npstac: avatar %s; plot: /usr/bin/python3 "
                  "scripts/plot_rock_calibration.py %s\n",
                  status.c_str(), f, f * st.sigma_t, f * st.tau, st.by_load ? "P" : "sigma_c",
                  r.best.mean, st.target, r.history.size(), make_cost.dt, make_cost.steps,
                  make_cost.wall, (st.dir / "bonds.ini").c_str(), st.dir.c_str());
  }
  return r.converged ? 0 : 3;
}

} // namespace

const config::Schema& rock_calibration_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

int rock_calibration_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  return run_study(cfg, ctx);
}

} // namespace pstac::studies
