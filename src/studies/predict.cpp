// The predict study: a saved surrogate (model.json) evaluated at given points or over a grid
// (a process map), with the predictive uncertainty where the model has one; on a grid, limits
// on outputs give each point's probability of meeting them all (the hybrid map), the fastest
// point that meets them (the operator query) and the next points worth running (active
// learning).
#include "studies/predict.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/summary_json.hpp"
#include "studies/binding.hpp"
#include "studies/design.hpp"
#include "studies/process_query.hpp"
#include "studies/surrogate_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sstream>

namespace pstac::studies {

namespace {

using config::Dim;
using config::Type;

config::Schema make_predict_schema() {
  config::Schema s;
  s.scenario = "predict";
  s.help = "Study: a trained surrogate (model.json) evaluated at new inputs.";
  auto& p = s.section("predict");
  p.help = "The model and the inputs.";
  p.keys = {
      config::required(config::existing_file("model", "A model.json written by scenario train.")),
      config::key("at", Type::String, Dim::None, "",
                  "Input points 'name=value, name=value; ...' (the model's units, SI for a "
                  "farm)."),
      config::key("grid", Type::String, Dim::None, "",
                  "Instead of `at`: a full grid 'name LO HI N, ...' over every input (a process "
                  "map; scripts/plot_surrogate_map.py draws it)."),
  };
  auto& q = s.section("query");
  q.help = "On a grid: limits on the outputs (the hybrid map), the best point within them, and "
           "proposed next design points.";
  q.keys = {
      config::key("limits", Type::String, Dim::None, "",
                  "'output < value, output > value, ...' in the model's units (SI for a farm); "
                  "each grid point gets the probability that all hold."),
      config::key("maximize", Type::String, Dim::None, "",
                  "The output to make largest among the points within the limits (e.g. "
                  "layer_throughput): the operator query's answer."),
      config::key("confidence", Type::Real, Dim::None, "0.9",
                  "The probability of meeting every limit that the answer needs (a network, "
                  "without uncertainty, counts its mean only).",
                  0.0, 1.0),
      config::key("propose", Type::Integer, Dim::None, "0",
                  "Grid points to propose for the next runs, where the map's verdict is least "
                  "certain (needs model = gp); written to proposed.csv, which a farm's "
                  "[design] type = table runs.",
                  0, 10000),
  };
  auto& out = s.section("output");
  out.help = "predictions.csv, query.json, proposed.csv.";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/predict", "Directory.")};
  return s;
}

// "name=value, name=value" -> pairs; throws InputError naming `where` for an item without '='.
std::vector<std::pair<std::string, std::string>> assignments(const std::string& text,
                                                             const std::string& where) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const std::string& item : split_list(text)) {
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw InputError(where + ": expected name=value, got '" + item + "'");
    out.emplace_back(trim_text(item.substr(0, eq)), trim_text(item.substr(eq + 1)));
  }
  return out;
}

// [predict] grid "name LO HI N, ...": every combination of the axes, the last input fastest
// (the full-factorial expansion of the farm's designs). Every input of the model needs an axis.
Eigen::MatrixXd grid_inputs(const config::Config& cfg, const SurrogateModel& m) {
  const std::string where = cfg.where("predict", "grid");
  std::vector<DesignFactor> axes(m.inputs.size());
  for (const std::string& item : split_list(cfg.string("predict", "grid"))) {
    std::istringstream in(item);
    std::string name;
    double lo = 0.0, hi = 0.0;
    long n = 0;
    if (!(in >> name >> lo >> hi >> n) || n < 2 || !(lo < hi))
      throw InputError(where + ": expected 'name LO HI N' with LO < HI and N >= 2, got '" + item +
                       "'");
    const auto it = std::find(m.inputs.begin(), m.inputs.end(), name);
    if (it == m.inputs.end())
      throw InputError(where + ": '" + name + "' is not an input of the model");
    DesignFactor& axis = axes[static_cast<std::size_t>(it - m.inputs.begin())];
    axis.name = name;
    for (long k = 0; k < n; ++k) {
      axis.level_si.push_back(lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(n - 1));
      axis.levels.emplace_back();
    }
  }
  for (std::size_t c = 0; c < axes.size(); ++c)
    if (axes[c].levels.empty())
      throw InputError(where + ": no axis for the model's input '" + m.inputs[c] + "'");
  const std::vector<DesignPoint> points = expand_design(DesignType::FullFactorial, axes, 0, 0);
  Eigen::MatrixXd x(static_cast<Eigen::Index>(points.size()),
                    static_cast<Eigen::Index>(axes.size()));
  for (std::size_t p = 0; p < points.size(); ++p)
    for (std::size_t c = 0; c < axes.size(); ++c)
      x(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(c)) = points[p].si[c];
  return x;
}

// [predict] at "name=value, ...; ...": one row per point, every input given.
Eigen::MatrixXd point_inputs(const config::Config& cfg, const SurrogateModel& m) {
  const std::string where = cfg.where("predict", "at");
  const std::vector<std::string> points = split_list(cfg.string("predict", "at"), ';');
  Eigen::MatrixXd x(static_cast<Eigen::Index>(points.size()),
                    static_cast<Eigen::Index>(m.inputs.size()));
  for (std::size_t p = 0; p < points.size(); ++p) {
    std::vector<bool> seen(m.inputs.size(), false);
    for (const auto& [name, value] : assignments(points[p], where)) {
      const auto it = std::find(m.inputs.begin(), m.inputs.end(), name);
      if (it == m.inputs.end())
        throw InputError(where + ": '" + name + "' is not an input of the model (" +
                         fmt::format("{}", fmt::join(m.inputs, ", ")) + ")");
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (value.empty() || *end != '\0')
        throw InputError(where + ": '" + value + "' is not a number");
      const auto c = static_cast<std::size_t>(it - m.inputs.begin());
      x(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(c)) = v;
      seen[c] = true;
    }
    for (std::size_t c = 0; c < seen.size(); ++c)
      if (!seen[c])
        throw InputError(
            fmt::format("{}: point {} does not give input '{}'", where, p + 1, m.inputs[c]));
  }
  return x;
}

std::string with_unit(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

// The operator query on the grid: the probability of meeting the limits per point, the best
// point within them, and the proposed points; returns query.json's content.
nlohmann::json run_query(const config::Config& cfg, const SurrogateModel& m,
                         const Eigen::MatrixXd& x, const Eigen::MatrixXd& y,
                         const Eigen::MatrixXd& sd, const std::vector<OutputLimit>& limits,
                         Eigen::VectorXd& probability, std::vector<long>& proposed) {
  nlohmann::json j;
  j["limits"] = cfg.string("query", "limits");
  probability = probability_within(y, sd, limits);
  const double confidence = cfg.real("query", "confidence");
  j["confidence"] = confidence;
  j["grid_points"] = x.rows();
  j["points_within"] = (probability.array() >= confidence).count();
  j["points_within_by_mean"] =
      (probability_within(y, Eigen::MatrixXd::Constant(y.rows(), y.cols(), std::nan("")), limits)
           .array() > 0.5)
          .count();
  if (const std::string want = trim_text(cfg.string("query", "maximize")); !want.empty()) {
    const auto it = std::find(m.outputs.begin(), m.outputs.end(), want);
    if (it == m.outputs.end())
      throw InputError(cfg.where("query", "maximize") + ": '" + want +
                       "' is not an output of the model");
    const auto c = static_cast<std::size_t>(it - m.outputs.begin());
    const long r = best_row(y, probability, c, confidence);
    j["maximize"] = want;
    if (r < 0) {
      j["answer"] = nullptr;
    } else {
      nlohmann::json a;
      for (std::size_t k = 0; k < m.inputs.size(); ++k)
        a["inputs"][m.inputs[k]] = x(r, static_cast<Eigen::Index>(k));
      for (std::size_t k = 0; k < m.outputs.size(); ++k) {
        const auto kc = static_cast<Eigen::Index>(k);
        a["outputs"][m.outputs[k]] = {
            {"mean", y(r, kc)},
            {"sd", std::isfinite(sd(r, kc)) ? nlohmann::json(sd(r, kc)) : nlohmann::json(nullptr)}};
      }
      a["probability_within"] = probability(r);
      j["answer"] = a;
    }
  }
  if (const long n = static_cast<long>(cfg.integer("query", "propose")); n > 0) {
    if (!m.has_uncertainty())
      throw InputError(cfg.where("query", "propose") + ": proposing points needs model = gp "
                                                       "(a network has no uncertainty)");
    proposed = propose_rows(m, x, limits, n);
    j["proposed"] = proposed.size();
  }
  return j;
}

} // namespace

const config::Schema& predict_schema() {
  static const config::Schema schema = make_predict_schema();
  return schema;
}

int predict_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const SurrogateModel m = SurrogateModel::load(cfg.string("predict", "model"));
  const bool has_at = !trim_text(cfg.string("predict", "at")).empty();
  const bool has_grid = !trim_text(cfg.string("predict", "grid")).empty();
  if (has_at == has_grid)
    throw InputError(cfg.source_file() + ": [predict] needs either `at` or `grid`");
  const std::vector<OutputLimit> limits =
      parse_limits(cfg.string("query", "limits"), m.outputs, cfg.where("query", "limits"));
  const bool query = !limits.empty() || !trim_text(cfg.string("query", "maximize")).empty() ||
                     cfg.integer("query", "propose") > 0;
  if (query && !has_grid)
    throw InputError(cfg.source_file() + ": [query] needs [predict] grid (the points it searches)");
  if (!trim_text(cfg.string("query", "maximize")).empty() && limits.empty())
    throw InputError(cfg.where("query", "maximize") + ": give [query] limits to maximise within");
  const Eigen::MatrixXd x = has_at ? point_inputs(cfg, m) : grid_inputs(cfg, m);
  Eigen::MatrixXd sd;
  const Eigen::MatrixXd y = m.predict(x, sd);
  Eigen::VectorXd probability;
  std::vector<long> proposed;
  // Every rank computes the same; rank 0 writes.
  const nlohmann::json q =
      query ? run_query(cfg, m, x, y, sd, limits, probability, proposed) : nlohmann::json();
  if (rank != 0) return 0;
  const std::filesystem::path dir = cfg.string("output", "dir");
  std::filesystem::create_directories(dir);
  const bool with_sd = m.has_uncertainty();
  std::string csv;
  for (std::size_t c = 0; c < m.inputs.size(); ++c) csv += (c ? "," : "") + m.inputs[c];
  for (const auto& o : m.outputs) csv += "," + o + (with_sd ? "," + o + "_sd" : "");
  if (!limits.empty()) csv += ",p_within";
  csv += "\n";
  for (Eigen::Index p = 0; p < x.rows(); ++p) {
    std::string line;
    for (Eigen::Index c = 0; c < x.cols(); ++c)
      line += fmt::format("{}{:.10g}", c ? "," : "", x(p, c));
    for (Eigen::Index c = 0; c < y.cols(); ++c) {
      line += fmt::format(",{:.10g}", y(p, c));
      if (with_sd) line += fmt::format(",{:.6g}", sd(p, c));
    }
    if (!limits.empty()) line += fmt::format(",{:.6g}", probability(p));
    csv += line + "\n";
    if (!ctx.nested && has_at) std::printf("pstac: predict: %s\n", line.c_str());
  }
  io::write_text_atomic(dir / "predictions.csv", csv);
  if (!ctx.nested && has_grid)
    std::printf("pstac: predict: %lld grid points in %s\n", static_cast<long long>(x.rows()),
                (dir / "predictions.csv").c_str());
  if (!query) return 0;
  io::write_json_atomic(dir / "query.json", q);
  if (cfg.integer("query", "propose") > 0) {
    // The proposed points, one row each, headed like a results table: a farm's
    // [design] type = table reads the columns by the factors' names.
    std::string pcsv = "point";
    for (std::size_t c = 0; c < m.inputs.size(); ++c)
      pcsv += "," + with_unit(m.inputs[c], m.input_units[c]);
    pcsv += "\n";
    for (std::size_t k = 0; k < proposed.size(); ++k) {
      pcsv += fmt::format("{}", k + 1);
      for (Eigen::Index c = 0; c < x.cols(); ++c)
        pcsv += fmt::format(",{:.10g}", x(proposed[k], c));
      pcsv += "\n";
    }
    io::write_text_atomic(dir / "proposed.csv", pcsv);
  }
  if (!ctx.nested) {
    std::printf("pstac: predict: %lld of %lld grid points meet %s with probability >= %.2f\n",
                static_cast<long long>(q["points_within"].get<long>()),
                static_cast<long long>(x.rows()), cfg.string("query", "limits").c_str(),
                cfg.real("query", "confidence"));
    if (q.contains("answer")) {
      if (q["answer"].is_null()) {
        std::printf("pstac: predict: no grid point meets the limits with that confidence\n");
      } else {
        std::string text;
        for (const auto& [k, v] : q["answer"]["inputs"].items())
          text += fmt::format("{}{} = {:.4g}", text.empty() ? "" : ", ", k, v.get<double>());
        const auto& o = q["answer"]["outputs"][q["maximize"].get<std::string>()];
        std::printf("pstac: predict: largest %s within the limits at %s: %.4g%s (P %.3f)\n",
                    q["maximize"].get<std::string>().c_str(), text.c_str(), o["mean"].get<double>(),
                    o["sd"].is_null() ? ""
                                      : fmt::format(" +- {:.2g}", o["sd"].get<double>()).c_str(),
                    q["answer"]["probability_within"].get<double>());
      }
    }
    if (!proposed.empty())
      std::printf("pstac: predict: %zu proposed points in %s\n", proposed.size(),
                  (dir / "proposed.csv").c_str());
  }
  return 0;
}

} // namespace pstac::studies
