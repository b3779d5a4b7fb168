// Study "fill_height" (thesis §6.4.1, table 6.3): the same rheometer at fills of several blade
// heights η. The particle count of the fill scales with the fill height; each run's energy
// gradient dE/dh is fitted by a straight line against the blade's depth below the bed surface,
// and compared with the tallest fill (taken as the true response) by the normalised RMS
// difference over the depths both reach.
#include "studies/fill_height.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "scenarios/flow_energy.hpp"
#include "scenarios/rheometer.hpp"
#include "studies/trial_log.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <sstream>

namespace pstac::studies {

namespace {

using config::Dim;
using config::Type;

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "fill_height";
  s.help = "Rheometer at several fill heights: dE/dh line fits and N-RMS error (table 6.3).";
  auto& f = s.section("fill_height");
  f.help = "Fills in blade heights; the fill's particle count scales with the fill height.";
  f.keys = {
      config::required(config::existing_file("rheometer", "Rheometer config of the runs.")),
      config::key("insert", Type::String, Dim::None, "fill", "[insert.NAME] of the fill."),
      config::required(config::key("reference_fill", Type::Real, Dim::Length, "",
                                   "Fill height the config's particle count gives.", 0)),
      config::required(config::key("blade_height", Type::Real, Dim::Length, "",
                                   "Blade height eta (48 mm blade: 10 mm).", 0)),
      config::key("fills", Type::String, Dim::None, "1.0, 1.5, 2.0, 2.5",
                  "Fill heights in blade heights, comma separated; the largest is the reference."),
  };
  auto& out = s.section("output");
  out.help = "Study directory: fill_height.csv and one rheometer run per fill.";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/fill-height", "Directory.")};
  return s;
}

std::vector<double> parse_list(const std::string& text, const std::string& where) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
    } catch (const std::exception&) {
      throw InputError(where + ": '" + item + "' is not a number");
    }
    if (!(v.back() > 0.0)) throw InputError(where + ": fills must be > 0");
  }
  if (v.size() < 2) throw InputError(where + ": give at least two fills");
  return v;
}

int run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const bool root = rank == 0;
  const std::filesystem::path dir = cfg.string("output", "dir");
  if (root) std::filesystem::create_directories(dir);
  MPI_Barrier(ctx.comm);
  const std::string F = "fill_height";
  std::vector<double> fills =
      parse_list(cfg.string(F, "fills"), cfg.source_file() + ": [fill_height] fills");
  std::sort(fills.begin(), fills.end());
  const double eta = cfg.real(F, "blade_height"), h_ref = cfg.real(F, "reference_fill");
  const std::string path = cfg.string(F, "rheometer"), ins = cfg.string(F, "insert");
  const config::Config base = config::load(path, {}, &scenarios::schema_of, ctx.comm);
  if (base.scenario() != "rheometer")
    throw InputError(path + ": the fill-height study needs a rheometer config");
  const double count0 = static_cast<double>(base.integer("insert." + ins, "count"));

  struct Run {
    double fill;
    long count;
    std::vector<double> depth, gradient;
    scenarios::LineFit fit;
  };
  std::vector<Run> runs;
  for (double f : fills) {
    const long count = std::lround(count0 * f * eta / h_ref);
    const std::string run_dir = (dir / fmt::format("fill-{:.2f}eta", f)).string();
    const config::Config c =
        config::load(path, {fmt::format("insert.{}.count={}", ins, count), "output.dir=" + run_dir},
                     &scenarios::schema_of, ctx.comm);
    scenarios::RunContext sub = ctx;
    sub.quiet = sub.nested = true;
    const scenarios::RheometerOutcome o = scenarios::rheometer_experiment(c, sub);
    Run r{f, count, {}, {}, {}};
    const double top = o.height.empty() ? 0.0 : o.height.front();
    for (std::size_t i = 0; i < o.height.size(); ++i) {
      r.depth.push_back(top - o.height[i]);
      r.gradient.push_back(o.gradient[i]);
    }
    r.fit = scenarios::fit_line(r.depth, r.gradient);
    if (root && !ctx.quiet)
      std::printf("pstac: fill %.2f eta (%ld particles): dE/dh = %.4g J/m2 x depth + %.4g J/m, "
                  "flow energy %.4g mJ, %.0f s\n",
                  f, count, r.fit.slope, r.fit.intercept, o.total_energy * 1e3, o.wall_seconds);
    runs.push_back(std::move(r));
  }
  TrialLog log(dir / "fill_height.csv",
               {"fill [eta]", "fill [m]", "particles", "slope [J/m2]", "intercept [J/m]",
                "nrms_vs_tallest [%]", "run_dir"},
               root);
  const Run& ref = runs.back();
  for (const Run& r : runs) {
    const double e =
        &r == &ref ? -1.0 : scenarios::nrms_percent(r.depth, r.gradient, ref.depth, ref.gradient);
    log.row({fmt::format("{:.3g}", r.fill), fmt::format("{:.6g}", r.fill * eta),
             std::to_string(r.count), fmt::format("{:.6g}", r.fit.slope),
             fmt::format("{:.6g}", r.fit.intercept), e < 0 ? "-" : fmt::format("{:.3f}", e),
             (dir / fmt::format("fill-{:.2f}eta", r.fill)).string()});
    if (root && !ctx.quiet)
      std::printf("pstac: fill %.2f eta: slope %.4g, intercept %.4g, N-RMS vs %.2f eta: %s\n",
                  r.fill, r.fit.slope, r.fit.intercept, ref.fill,
                  e < 0 ? "-" : fmt::format("{:.2f} %", e).c_str());
  }
  if (root && !ctx.quiet)
    std::printf("pstac: table in %s; plot: /usr/bin/python3 scripts/plot_fill_height.py %s\n",
                (dir / "fill_height.csv").c_str(), dir.c_str());
  return 0;
}

} // namespace

const config::Schema& fill_height_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

int fill_height_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  return run(cfg, ctx);
}

} // namespace pstac::studies
