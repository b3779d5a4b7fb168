#include "studies/synthesize.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "io/atomic_file.hpp"
#include "io/measured_data.hpp"
#include "io/summary_json.hpp"
#include "studies/binding.hpp"
#include "studies/misfit_stats.hpp"
#include "studies/run_farm.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <random>

namespace pstac::studies {

namespace {

using config::Dim;
using config::Type;

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "synthesize";
  s.help = "Synthetic measured data: a scenario at planned conditions, a hidden model, noise.";
  auto& y = s.section("synthesize");
  y.help = "What to run, at which conditions, with what hidden model and noise.";
  y.keys = {
      config::required(config::existing_file("config", "Scenario config of the runs.")),
      config::required(config::existing_file(
          "plan", "Conditions per row: a measured-data file (docs/measured-data.md) whose "
                  "columns hold the conditions.")),
      config::key("conditions", Type::String, Dim::None, "",
                  "Plan columns and the keys they set: 'COLUMN:section.key, ...'."),
      config::required(config::key("outputs", Type::String, Dim::None, "",
                                   "Columns to write: 'COLUMN:output:UNIT:SIGMA, ...' (SIGMA in "
                                   "UNIT: the Gaussian noise added and written as COLUMN_u).")),
      config::key("hidden", Type::String, Dim::None, "",
                  "Overrides of the hidden model: 'section.key=value, ...' (empty: none)."),
      config::key("seed", Type::Integer, Dim::None, "1", "Seed of the noise.", 0, 1e18),
      config::key("replicates", Type::Integer, Dim::None, "1",
                  "Runs averaged per row (chaotic experiments).", 1, 1000),
      config::key("replicate_key", Type::String, Dim::None, "",
                  "Integer key set to 1001.. between replicates (e.g. simulation.seed)."),
      config::key("experiment", Type::String, Dim::None, "synthetic",
                  "experiment: line of the measured file."),
      config::key("ranks_per_run", Type::Integer, Dim::None, "1", "MPI ranks per run.", 1, 1e6),
      config::required(config::key("measured", Type::Path, Dim::None, "",
                                   "Measured file to write (relative to this config).")),
      config::required(config::key("truth", Type::Path, Dim::None, "",
                                   "Truth file to write (JSON: hidden model, noise, seed).")),
  };
  auto& out = s.section("output");
  out.help = "Working directory of the runs (runs.tsv).";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/synthesize", "Directory.")};
  return s;
}

struct OutCol {
  std::string column, output, unit;
  double sigma = 0, to_si = 1;
};

} // namespace

const config::Schema& synthesize_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

namespace {
int synthesize(const config::Config& cfg, const scenarios::RunContext& ctx);
}

int synthesize_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  try {
    return synthesize(cfg, ctx); // set-up errors are the same on every rank: print once
  } catch (const CollectiveInputError&) {
    throw;
  } catch (const InputError& e) {
    throw CollectiveInputError(e.what());
  }
}

namespace {

int synthesize(const config::Config& cfg, const scenarios::RunContext& ctx) {
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const std::string where = cfg.source_file() + ": [synthesize]";
  const std::string config_path = cfg.string("synthesize", "config");
  const config::Config base = config::load(config_path, {}, &scenarios::schema_of, ctx.comm);
  const scenarios::ScenarioInfo* info = scenarios::find(base.scenario());
  if (!info || !info->measure)
    throw InputError(where + " config: scenario '" + base.scenario() + "' has no outputs");
  const io::MeasuredData plan = io::read_measured_data(cfg.string("synthesize", "plan"));
  const std::vector<ConditionBinding> conds =
      bind_conditions(plan, cfg.string("synthesize", "conditions"), base.scenario(), where);
  std::vector<OutCol> outs;
  for (const std::string& item : split_list(cfg.string("synthesize", "outputs"))) {
    const auto f = split_list(item, ':');
    if (f.size() != 4)
      throw InputError(where + " outputs: '" + item + "' is not COLUMN:output:UNIT:SIGMA");
    OutCol o{f[0], f[1], f[2]};
    const scenarios::OutputSpec* spec = info->output(o.output);
    if (!spec)
      throw InputError(where + " outputs: scenario '" + info->name + "' has no output '" +
                       o.output + "'");
    std::string si;
    if (!io::unit_to_si(o.unit, o.to_si, si))
      throw InputError(where + " outputs: unknown unit '" + o.unit + "'");
    if (si != units::si_name(spec->dim))
      throw InputError(where + " outputs: '" + o.output + "' is not in units of [" + o.unit + "]");
    o.sigma = std::strtod(f[3].c_str(), nullptr);
    if (!(o.sigma >= 0))
      throw InputError(where + " outputs: sigma of '" + o.column + "' must be >= 0");
    outs.push_back(o);
  }
  std::vector<std::string> hidden;
  for (const std::string& h : split_list(cfg.string("synthesize", "hidden"))) {
    const auto eq = h.find('=');
    if (eq == std::string::npos)
      throw InputError(where + " hidden: '" + h + "' is not section.key=value");
    require_key(base.scenario(), trim_text(h.substr(0, eq)), where + " hidden");
    hidden.push_back(trim_text(h.substr(0, eq)) + "=" + trim_text(h.substr(eq + 1)));
  }
  const int reps = static_cast<int>(cfg.integer("synthesize", "replicates"));
  const std::string rep_key = cfg.string("synthesize", "replicate_key");
  if (reps > 1 && rep_key.empty()) throw InputError(where + ": replicates > 1 needs replicate_key");

  RunFarm farm(ctx.comm, static_cast<int>(cfg.integer("synthesize", "ranks_per_run")),
               cfg.string("output", "dir"), false, ctx.quiet);
  std::vector<FarmJob> jobs;
  for (std::size_t row = 0; row < plan.rows.size(); ++row)
    for (int r = 0; r < reps; ++r) {
      FarmJob j{config_path, base.scenario(), {}};
      for (const auto& c : conds)
        j.overrides.push_back(condition_override(c, plan.rows[row][c.index]));
      j.overrides.insert(j.overrides.end(), hidden.begin(), hidden.end());
      if (!rep_key.empty()) j.overrides.push_back(fmt::format("{}={}", rep_key, 1001 + r));
      jobs.push_back(j);
    }
  const auto res = farm.run(jobs);
  std::mt19937_64 rng(static_cast<std::uint64_t>(cfg.integer("synthesize", "seed")));
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::string text =
      "# pstac measured data v1\n# experiment: " + cfg.string("synthesize", "experiment") + "\n";
  text += fmt::format("# source: synthetic, made by pstac synthesize from {} (hidden model and "
                      "noise seed kept apart in the truth file)\n",
                      config_path);
  text += fmt::format(
      "# replicates: {}\n# uncertainty: one standard deviation: the added noise and the standard "
      "error of the replicates' mean combined\n",
      reps);
  std::vector<int> cols;
  for (const ConditionBinding* c : distinct_conditions(conds)) cols.push_back(c->index);
  std::string header;
  for (int i : cols)
    header +=
        (header.empty() ? "" : ", ") + plan.columns[i].name + " [" + plan.columns[i].unit + "]";
  for (const auto& o : outs)
    header += (header.empty() ? "" : ", ") +
              fmt::format("{} [{}], {}_u [{}]", o.column, o.unit, o.column, o.unit);
  text += header + "\n";
  nlohmann::json truth;
  truth["hidden"] = hidden;
  truth["seed"] = cfg.integer("synthesize", "seed");
  truth["config"] = config_path;
  nlohmann::json clean = nlohmann::json::array();
  for (std::size_t row = 0; row < plan.rows.size(); ++row) {
    std::string line;
    for (int i : cols)
      line += (line.empty() ? "" : ", ") +
              fmt::format("{:.10g}", plan.rows[row][i] / plan.columns[i].to_si);
    nlohmann::json crow = nlohmann::json::object();
    for (const auto& o : outs) {
      std::vector<double> v;
      for (int r = 0; r < reps; ++r) {
        const FarmResult& fr = res[row * reps + r];
        if (!fr.ok)
          throw RunError(fmt::format("{}: the run of plan row {} failed", where, row + 1));
        v.push_back(fr.outputs.at(o.output));
      }
      const MeanSe ms = mean_se(v);
      const double mean = ms.mean / o.to_si, se = ms.se / o.to_si;
      if (!std::isfinite(mean))
        throw RunError(
            fmt::format("{}: output '{}' is undefined at plan row {}", where, o.output, row + 1));
      const double noisy = mean + o.sigma * gauss(rng);
      crow[o.column] = mean;
      // The stated uncertainty is the whole scatter of the value: the added noise and, for a
      // chaotic experiment, the replicates' own (what repeated measurements would show).
      line += fmt::format(", {:.10g}, {:.6g}", noisy, std::sqrt(o.sigma * o.sigma + se * se));
    }
    clean.push_back(crow);
    text += line + "\n";
  }
  truth["noise_free"] = clean;
  if (rank == 0) {
    io::write_text_atomic(cfg.string("synthesize", "measured"), text);
    io::write_json_atomic(cfg.string("synthesize", "truth"), truth);
    if (!ctx.nested)
      std::printf("pstac: synthesize: %zu rows written to %s (truth in %s)\n", plan.rows.size(),
                  cfg.string("synthesize", "measured").c_str(),
                  cfg.string("synthesize", "truth").c_str());
  }
  return 0;
}

} // namespace

} // namespace pstac::studies
