// The farm study: the design's points are expanded from [factor.NAME] sections, every point
// is validated (its config loads with the factor values) before anything runs, then the
// points run in slices of one per rank group on RunFarm (cache and runs.tsv make a restarted
// farm repeat no finished run). A failed point is tried again `retries` times, then reported.
// Each point runs into runs/point-NNNN.partial, renamed to runs/point-NNNN once it finished,
// so a run directory is complete or absent. results.csv holds the factors, the outputs, the
// status and the wall time of every point.
#include "studies/farm.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "io/atomic_file.hpp"
#include "io/summary_json.hpp"
#include "studies/binding.hpp"
#include "studies/design.hpp"
#include "studies/results_table.hpp"
#include "studies/run_farm.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <mpi.h>
#include <nlohmann/json.hpp>

namespace pstac::studies {

namespace {

using config::Dim;
using config::Type;

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "farm";
  s.help = "Study: a design of simulations over a base config, run by groups of ranks, into one "
           "results table.";
  auto& f = s.section("farm");
  f.help = "The base config and how its design points are run.";
  f.keys = {
      config::required(config::existing_file(
          "base", "Config every design point runs (a pile, rheometer or impact scenario).")),
      config::key("ranks_per_run", Type::Integer, Dim::None, "1",
                  "Ranks of one run: the ranks are split into groups of this many, each group "
                  "runs one point at a time.",
                  1, 1e6),
      config::key("retries", Type::Integer, Dim::None, "1",
                  "Times a failed point is run again before it is reported as failed.", 0, 10),
      config::key("resume", Type::Bool, Dim::None, "true",
                  "Skip points that a finished run of the same design (runs.tsv) already has."),
      config::key("outputs", Type::String, Dim::None, "",
                  "Scenario outputs in the table, comma-separated (empty: all of them)."),
      config::key("only", Type::String, Dim::None, "",
                  "Run only these points, 'N' or 'A-B' (1-based; a Slurm array task runs its "
                  "own), and write no table; empty: every point, then the table."),
      config::key("gather", Type::Bool, Dim::None, "false",
                  "Run nothing: build results.csv from the runs already logged (runs.tsv) by "
                  "earlier farms or array tasks; points never run are 'missing' (exit 3)."),
  };
  auto& d = s.section("design");
  d.help = "How the factors' levels or ranges become design points.";
  d.keys = {
      config::choice("type", {"full_factorial", "lhs", "sobol", "table"}, "full_factorial",
                     "full_factorial: every combination of the levels; lhs: Latin hypercube "
                     "over the ranges; sobol: Sobol sequence over the ranges; table: the rows "
                     "of a CSV (e.g. the proposed.csv of scenario predict)."),
      config::key("table", Type::Path, Dim::None, "",
                  "type = table: a CSV with a column per factor, named as the factor (SI, an "
                  "optional unit in brackets in the header), one point per row."),
      config::key("points", Type::Integer, Dim::None, "0",
                  "Points of an lhs or sobol design (not used by full_factorial).", 0, 1e7),
      config::key("seed", Type::Integer, Dim::None, "1", "Seed of the Latin hypercube.", 0, 1e18),
  };
  auto& fac = s.section("factor");
  fac.family = true;
  fac.instance_parts = 1;
  fac.help = "A factor of the design: [factor.NAME] sets one config key of the base config.";
  fac.keys = {
      config::required(config::key("key", Type::String, Dim::None, "",
                                   "The config key it sets, e.g. contact.glass.glass.friction.")),
      config::key("levels", Type::String, Dim::None, "",
                  "full_factorial: the values, comma-separated, units allowed (40mm/s, ...); "
                  "semicolons instead for values that hold commas (vectors)."),
      config::key("range", Type::String, Dim::None, "", "lhs and sobol: 'LO, HI', units allowed."),
      config::choice("scale", {"linear", "log"}, "linear",
                     "Spacing of lhs/sobol values over the range."),
  };
  auto& out = s.section("output");
  out.help = "Study directory: results.csv, farm.json, runs.tsv and runs/point-NNNN.";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/farm", "Directory.")};
  return s;
}

// The design, as read and checked from the config.
struct Design {
  std::string base;     // the base config's path
  std::string scenario; // its scenario
  const scenarios::ScenarioInfo* info = nullptr;
  std::vector<DesignFactor> factors;
  std::vector<Dim> dims; // of each factor's key (None for text values)
  std::vector<DesignPoint> points;
  std::vector<std::string> outputs; // in the table
};

double parse_si(const std::string& text, Dim dim, const std::string& at) {
  std::string err;
  const std::optional<double> v = units::parse(trim_text(text), dim, err);
  if (!v) throw InputError(at + ": '" + trim_text(text) + "': " + err);
  return *v;
}

DesignFactor read_factor(const config::Config& cfg, const std::string& name,
                         const std::string& scenario, DesignType type, bool from_table, Dim& dim) {
  const std::string sec = "factor." + name;
  DesignFactor f;
  f.name = name;
  f.key = cfg.string(sec, "key");
  const config::KeySpec& spec = require_key(scenario, f.key, cfg.where(sec, "key"));
  const bool numeric = spec.type == Type::Real || spec.type == Type::Integer;
  dim = numeric ? spec.dim : Dim::None;
  f.integer = spec.type == Type::Integer;
  f.log = cfg.string(sec, "scale") == "log";
  if (type == DesignType::FullFactorial) {
    // Values that hold commas themselves (vectors) are separated by semicolons.
    const std::string& text = cfg.string(sec, "levels");
    f.levels = split_list(text, text.find(';') != std::string::npos ? ';' : ',');
    if (f.levels.empty())
      throw InputError(cfg.where(sec, "levels") +
                       ": a full_factorial design needs the factor's levels");
    for (const std::string& l : f.levels)
      f.level_si.push_back(numeric ? parse_si(l, dim, cfg.where(sec, "levels")) : std::nan(""));
    return f;
  }
  if (!numeric)
    throw InputError(cfg.where(sec, "key") + ": '" + f.key +
                     "' is not a number; an lhs, sobol or table design needs numeric factors (a "
                     "full_factorial one takes levels of any kind)");
  if (from_table) return f; // the values come from the table's column of this name
  const std::vector<std::string> r = split_list(cfg.string(sec, "range"));
  if (r.size() != 2)
    throw InputError(cfg.where(sec, "range") + ": expected 'LO, HI' for an lhs or sobol design");
  f.lo = parse_si(r[0], dim, cfg.where(sec, "range"));
  f.hi = parse_si(r[1], dim, cfg.where(sec, "range"));
  if (!(f.lo < f.hi)) throw InputError(cfg.where(sec, "range") + ": LO must be below HI");
  if (f.log && !(f.lo > 0.0))
    throw InputError(cfg.where(sec, "scale") + ": a log scale needs a positive range");
  return f;
}

std::string unit_suffix(Dim dim);

// [design] type = table: one point per row of the table, the factors' columns by name; a unit
// in a header must be the factor key's SI unit.
std::vector<DesignPoint> table_points(const std::string& path,
                                      const std::vector<DesignFactor>& factors,
                                      const std::vector<Dim>& dims) {
  std::vector<std::string> names;
  for (const DesignFactor& f : factors) names.push_back(f.name);
  const TableColumns cols = read_results_columns(path, names);
  for (std::size_t k = 0; k < factors.size(); ++k)
    if (!cols.units[k].empty() && " [" + cols.units[k] + "]" != unit_suffix(dims[k]))
      throw InputError(fmt::format(
          "{}: column '{}' is in [{}]; the factor's key takes{}", path, names[k], cols.units[k],
          unit_suffix(dims[k]).empty() ? " a plain number" : unit_suffix(dims[k])));
  std::vector<DesignPoint> out;
  for (Eigen::Index r = 0; r < cols.values.rows(); ++r) {
    DesignPoint p;
    for (std::size_t k = 0; k < factors.size(); ++k) {
      const double v = cols.values(r, static_cast<Eigen::Index>(k));
      p.si.push_back(factors[k].integer ? std::round(v) : v);
      p.text.push_back(factors[k].integer ? fmt::format("{:.0f}", v) : fmt::format("{:.17g}", v));
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<std::string> overrides_of(const Design& d, std::size_t p) {
  std::vector<std::string> ov;
  for (std::size_t k = 0; k < d.factors.size(); ++k)
    ov.push_back(d.factors[k].key + "=" + d.points[p].text[k]);
  return ov;
}

// Reads the design and loads the base config at every point (on every rank), so that a level
// outside its key's range or a bad value stops the study before anything runs.
Design read_design(const config::Config& cfg, MPI_Comm comm) {
  Design d;
  d.base = cfg.string("farm", "base");
  const config::Config base = config::load(d.base, {}, &scenarios::schema_of, comm);
  d.scenario = base.scenario();
  d.info = scenarios::find(d.scenario);
  if (!d.info || !d.info->measure)
    throw InputError(cfg.where("farm", "base") + ": scenario '" + d.scenario +
                     "' has no outputs a farm can tabulate (pile, rheometer and impact have)");
  const std::string t = cfg.string("design", "type");
  const bool from_table = t == "table";
  const DesignType type = t == "lhs"     ? DesignType::LatinHypercube
                          : t == "sobol" ? DesignType::Sobol
                          : from_table   ? DesignType::LatinHypercube // numeric factors, no levels
                                         : DesignType::FullFactorial;
  const long points = static_cast<long>(cfg.integer("design", "points"));
  if (from_table && cfg.string("design", "table").empty())
    throw InputError(cfg.where("design", "type") + ": a table design needs [design] table");
  if (!from_table && type != DesignType::FullFactorial && points < 1)
    throw InputError(cfg.where("design", "points") + ": an " + t + " design needs points >= 1");
  const std::vector<std::string> names = cfg.instances("factor");
  if (names.empty()) throw InputError(cfg.source_file() + ": a farm needs [factor.NAME] sections");
  for (const std::string& n : names) {
    Dim dim = Dim::None;
    d.factors.push_back(read_factor(cfg, n, d.scenario, type, from_table, dim));
    d.dims.push_back(dim);
  }
  d.points = from_table ? table_points(cfg.string("design", "table"), d.factors, d.dims)
                        : expand_design(type, d.factors, points,
                                        static_cast<std::uint64_t>(cfg.integer("design", "seed")));
  for (const auto& o : d.info->outputs) d.outputs.push_back(o.name);
  if (const std::string want = cfg.string("farm", "outputs"); !want.empty()) {
    d.outputs = split_list(want);
    for (const std::string& o : d.outputs)
      if (!d.info->output(o))
        throw InputError(cfg.where("farm", "outputs") + ": '" + o + "' is not an output of " +
                         d.scenario);
  }
  for (std::size_t p = 0; p < d.points.size(); ++p) {
    try {
      config::load(d.base, overrides_of(d, p), &scenarios::schema_of, comm);
    } catch (const InputError& e) {
      throw InputError(
          fmt::format("{}: design point {} does not load: {}", cfg.source_file(), p + 1, e.what()));
    }
  }
  return d;
}

std::string unit_suffix(Dim dim) {
  if (dim == Dim::None) return "";
  return " [" + units::si_name(dim) + "]";
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// results.csv: one row per point with its factors, outputs, status and wall time.
std::string results_table(const Design& d, const std::vector<FarmResult>& res,
                          const std::vector<std::string>& dirs) {
  std::string s = "point";
  for (std::size_t k = 0; k < d.factors.size(); ++k)
    s += "," + csv_field(d.factors[k].name + unit_suffix(d.dims[k]));
  for (const std::string& o : d.outputs)
    s += "," + csv_field(o + unit_suffix(d.info->output(o)->dim));
  s += ",status,wall_time [s],run_dir\n";
  for (std::size_t p = 0; p < d.points.size(); ++p) {
    s += std::to_string(p + 1);
    for (std::size_t k = 0; k < d.factors.size(); ++k) {
      s += ',';
      s += std::isnan(d.points[p].si[k]) ? csv_field(d.points[p].text[k])
                                         : fmt::format("{:.10g}", d.points[p].si[k]);
    }
    for (const std::string& o : d.outputs) {
      const auto it = res[p].outputs.find(o);
      const double v = res[p].ok && it != res[p].outputs.end() ? it->second : std::nan("");
      s += std::isnan(v) ? std::string(",") : fmt::format(",{:.10g}", v);
    }
    s += fmt::format(",{},{:.3g},{}\n", res[p].ok ? "ok" : (res[p].ran ? "failed" : "missing"),
                     res[p].wall_seconds, csv_field(res[p].ok ? dirs[p] : std::string()));
  }
  return s;
}

// [farm] only: the 0-based points an invocation runs ("" = all of them).
std::vector<std::size_t> selected_points(const config::Config& cfg, std::size_t n) {
  const std::string text = trim_text(cfg.string("farm", "only"));
  std::vector<std::size_t> all;
  if (text.empty()) {
    for (std::size_t p = 0; p < n; ++p) all.push_back(p);
    return all;
  }
  const auto dash = text.find('-');
  char* end = nullptr;
  const long a = std::strtol(text.c_str(), &end, 10);
  long b = a;
  bool ok = end != text.c_str() && (dash == std::string::npos ? *end == '\0' : *end == '-');
  if (ok && dash != std::string::npos) {
    const char* rest = text.c_str() + dash + 1;
    b = std::strtol(rest, &end, 10);
    ok = end != rest && *end == '\0';
  }
  if (!ok || a < 1 || b < a || b > static_cast<long>(n))
    throw InputError(fmt::format("{}: '{}': expected N or A-B with 1 <= A <= B <= {} (the "
                                 "design's points)",
                                 cfg.where("farm", "only"), text, n));
  for (long p = a; p <= b; ++p) all.push_back(static_cast<std::size_t>(p - 1));
  return all;
}

} // namespace

const config::Schema& farm_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

int farm_check(const config::Config& cfg, const scenarios::RunContext& ctx) {
  const Design d = read_design(cfg, ctx.comm);
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  if (rank == 0) {
    std::printf("pstac: check: farm of %zu %s runs of %s:\n", d.points.size(), d.scenario.c_str(),
                d.base.c_str());
    for (std::size_t p = 0; p < d.points.size(); ++p) {
      std::string line;
      for (const std::string& o : overrides_of(d, p)) line += (line.empty() ? "" : ", ") + o;
      std::printf("  point %zu: %s\n", p + 1, line.c_str());
    }
  }
  return 0;
}

int farm_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  const auto t0 = std::chrono::steady_clock::now();
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const bool root = rank == 0;
  const Design d = read_design(cfg, ctx.comm);
  const std::filesystem::path dir = cfg.string("output", "dir");
  if (root) {
    std::filesystem::create_directories(dir / "runs");
    io::write_text_atomic(dir / "config.ini", cfg.effective_ini());
  }
  MPI_Barrier(ctx.comm);
  // A gather reads the log whatever `resume` says; array tasks append to the same log.
  RunFarm farm(ctx.comm, static_cast<int>(cfg.integer("farm", "ranks_per_run")), dir,
               cfg.boolean("farm", "resume") || cfg.boolean("farm", "gather"), ctx.quiet);
  const bool writes_dir = d.scenario != "impact";
  std::vector<FarmJob> jobs;
  std::vector<std::string> dirs(d.points.size());
  for (std::size_t p = 0; p < d.points.size(); ++p) {
    FarmJob j{d.base, d.scenario, overrides_of(d, p)};
    if (writes_dir) {
      dirs[p] = (dir / "runs" / fmt::format("point-{:04d}", p + 1)).string();
      j.overrides.push_back("output.dir=" + dirs[p] + ".partial");
    }
    jobs.push_back(std::move(j));
  }
  if (root && !ctx.quiet)
    std::printf("pstac: farm: %zu points of %s (%s), %d group(s) of %lld rank(s)\n",
                d.points.size(), d.base.c_str(), cfg.string("design", "type").c_str(),
                farm.groups(), cfg.integer("farm", "ranks_per_run"));
  const bool gather = cfg.boolean("farm", "gather");
  const std::vector<std::size_t> chosen =
      gather ? std::vector<std::size_t>{} : selected_points(cfg, jobs.size());
  const bool partial = chosen.size() != jobs.size() && !gather;
  // A slice of one job per group at a time, so that progress can be told.
  std::vector<FarmResult> res(jobs.size());
  const long retries = cfg.integer("farm", "retries");
  long retried = 0;
  auto finish = [&](std::size_t p) {
    // Complete: the .partial directory takes its final name (an older one is replaced).
    if (!root || !writes_dir || !res[p].ok) return;
    const std::filesystem::path done = dirs[p], unfinished = dirs[p] + ".partial";
    if (std::filesystem::exists(unfinished)) {
      std::filesystem::remove_all(done);
      std::filesystem::rename(unfinished, done);
    }
  };
  const std::size_t slice = static_cast<std::size_t>(std::max(1, farm.groups()));
  std::size_t done = 0, failed = 0;
  for (std::size_t begin = 0; begin < chosen.size(); begin += slice) {
    const std::size_t end = std::min(chosen.size(), begin + slice);
    std::vector<std::size_t> todo(chosen.begin() + static_cast<long>(begin),
                                  chosen.begin() + static_cast<long>(end));
    for (long attempt = 0; !todo.empty() && attempt <= retries; ++attempt) {
      std::vector<FarmJob> batch;
      for (std::size_t p : todo) batch.push_back(jobs[p]);
      const std::vector<FarmResult> r = farm.run(batch);
      std::vector<std::size_t> again;
      for (std::size_t k = 0; k < todo.size(); ++k) {
        res[todo[k]] = r[k];
        if (r[k].ok)
          finish(todo[k]);
        else
          again.push_back(todo[k]);
      }
      if (!again.empty() && attempt < retries) {
        retried += static_cast<long>(again.size());
        if (root && !ctx.quiet)
          std::printf("pstac: farm: %zu point(s) failed, trying again\n", again.size());
      }
      todo = std::move(again);
    }
    failed += todo.size();
    done = end;
    if (root && !ctx.quiet) {
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("pstac: farm: %zu of %zu points done (%zu failed), wall %.0f s, ETA %.0f s\n",
                  done, chosen.size(), failed, wall,
                  wall * static_cast<double>(chosen.size() - done) / static_cast<double>(done));
      std::fflush(stdout);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (partial) { // an array task: its runs are in runs.tsv; the gather writes the table
    if (root && !ctx.nested)
      std::printf("pstac: farm: ran points %s (%zu failed); gather with --set farm.gather=true\n",
                  cfg.string("farm", "only").c_str(), failed);
    return failed == 0 ? 0 : 3;
  }
  std::size_t missing = 0;
  long from_log = farm.cache_hits();
  if (gather) {
    // Every point from the log: what no farm or array task ran is missing.
    const std::vector<FarmResult> logged = farm.lookup(jobs);
    for (std::size_t p = 0; p < jobs.size(); ++p) {
      res[p] = logged[p];
      if (!res[p].ok) ++missing;
    }
    from_log += static_cast<long>(jobs.size() - missing);
  }
  if (root) {
    io::write_text_atomic(dir / "results.csv", results_table(d, res, dirs));
    nlohmann::json j;
    j["study"] = "farm";
    j["base"] = d.base;
    j["scenario"] = d.scenario;
    j["design"] = cfg.string("design", "type");
    j["points"] = d.points.size();
    j["failed"] = failed;
    j["missing"] = missing;
    j["retried"] = retried;
    j["runs"] = farm.runs();
    j["from_log_or_cache"] = from_log;
    j["groups"] = farm.groups();
    j["wall_time_s"] = wall;
    io::write_json_atomic(dir / "farm.json", j);
    if (!ctx.nested)
      std::printf("pstac: farm: %zu points, %zu failed, %ld runs (%ld from the log); results in "
                  "%s\n",
                  d.points.size(), failed, farm.runs(), from_log, (dir / "results.csv").c_str());
  }
  if (root && missing > 0 && !ctx.nested)
    std::printf("pstac: farm: %zu point(s) are not in runs.tsv (never run, or failed): "
                "'missing' in results.csv\n",
                missing);
  return failed == 0 && missing == 0 ? 0 : 3;
}

} // namespace pstac::studies
