// The train study: reads the input and output columns of a results table (status ok rows),
// splits off test rows (every k-th after a seeded shuffle), scales every column to [-1, 1] on
// the training rows, trains the network of the thesis' table 7.4 (by default 200 sigmoid units,
// L2 lambda 0.1) data-parallel over the ranks, and reports N-RMS % and R per output on the
// training and the test rows (the thesis' table 7.5), with k-fold cross-validation when asked.
// The predict study loads model.json and evaluates it at given inputs.
#include "studies/train.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/summary_json.hpp"
#include "studies/binding.hpp"
#include "studies/design.hpp"
#include "studies/results_table.hpp"
#include "studies/surrogate_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <sstream>

namespace pstac::studies {

namespace {

using config::Dim;
using config::Type;

config::Schema make_train_schema() {
  config::Schema s;
  s.scenario = "train";
  s.help = "Study: a surrogate network fitted to a results table (thesis table 7.4).";
  auto& t = s.section("train");
  t.help = "The table, its columns and the network and training settings.";
  t.keys = {
      config::required(config::existing_file("table", "Results table (a farm's results.csv).")),
      config::required(
          config::key("inputs", Type::String, Dim::None, "", "Input columns, comma-separated.")),
      config::required(
          config::key("outputs", Type::String, Dim::None, "", "Output columns, comma-separated.")),
      config::key("hidden", Type::Integer, Dim::None, "200",
                  "Sigmoid units of the hidden layer (thesis: 200).", 1, 1e5),
      config::choice("optimizer", {"adam", "gd"}, "adam",
                     "adam, or gd: plain full-batch gradient descent (the thesis')."),
      config::key("learning_rate", Type::Real, Dim::None, "0.01",
                  "Step size (the thesis' gradient descent: 1e-4).", 0, 10),
      config::key("l2", Type::Real, Dim::None, "0.1",
                  "L2 penalty lambda on the weights, 0.5 lambda |w|^2 / n (thesis: 0.1).", 0, 1e6),
      config::key("epochs", Type::Integer, Dim::None, "5000", "Full-batch training steps.", 1, 1e9),
      config::key("test_fraction", Type::Real, Dim::None, "0.22",
                  "Fraction of the rows held out for testing (thesis: 10 of 45).", 0, 0.9),
      config::key("folds", Type::Integer, Dim::None, "0",
                  "k-fold cross-validation over all rows (0: none).", 0, 100),
      config::key("seed", Type::Integer, Dim::None, "1",
                  "Seed of the test split and of the initial weights.", 0, 1e18),
  };
  auto& out = s.section("output");
  out.help = "model.json, train.json (errors, timing), predictions.csv.";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/train", "Directory.")};
  return s;
}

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
  auto& out = s.section("output");
  out.help = "predictions.csv.";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/predict", "Directory.")};
  return s;
}

Eigen::MatrixXd rows_of(const Eigen::MatrixXd& m, const std::vector<long>& idx) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(idx.size()), m.cols());
  for (std::size_t k = 0; k < idx.size(); ++k)
    out.row(static_cast<Eigen::Index>(k)) = m.row(idx[k]);
  return out;
}

struct Fitted {
  SurrogateModel model;
  TrainReport report;
};

Fitted fit(const TableColumns& in, const TableColumns& out, const std::vector<long>& train,
           const TrainSettings& s, int hidden, std::uint64_t seed, MPI_Comm comm) {
  Fitted f;
  const Eigen::MatrixXd x = rows_of(in.values, train), t = rows_of(out.values, train);
  f.model.input_scaling = ColumnScaling::fit(x);
  f.model.output_scaling = ColumnScaling::fit(t);
  f.model.network =
      SigmoidNetwork(static_cast<int>(x.cols()), hidden, static_cast<int>(t.cols()), seed);
  f.report = train_network(f.model.network, f.model.input_scaling.to_unit(x),
                           f.model.output_scaling.to_unit(t), s, comm);
  f.model.inputs = in.names;
  f.model.input_units = in.units;
  f.model.outputs = out.names;
  f.model.output_units = out.units;
  return f;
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

// N-RMS % and R of each output on some rows.
nlohmann::json errors(const SurrogateModel& m, const TableColumns& in, const TableColumns& out,
                      const std::vector<long>& idx) {
  nlohmann::json j = nlohmann::json::object();
  if (idx.size() < 2) return j;
  const Eigen::MatrixXd p = m.predict(rows_of(in.values, idx));
  const Eigen::MatrixXd t = rows_of(out.values, idx);
  // In % of the output's range over the whole table: a small test set's own range would make
  // the same errors look several times larger.
  for (Eigen::Index c = 0; c < t.cols(); ++c) {
    const double range = out.values.col(c).maxCoeff() - out.values.col(c).minCoeff();
    j[out.names[static_cast<std::size_t>(c)]] = {
        {"nrms_percent", nrms_percent(p.col(c), t.col(c), range)},
        {"r", pearson_r(p.col(c), t.col(c))}};
  }
  return j;
}

} // namespace

const config::Schema& train_schema() {
  static const config::Schema schema = make_train_schema();
  return schema;
}

const config::Schema& predict_schema() {
  static const config::Schema schema = make_predict_schema();
  return schema;
}

int train_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  int rank = 0, nranks = 1;
  MPI_Comm_rank(ctx.comm, &rank);
  MPI_Comm_size(ctx.comm, &nranks);
  const bool root = rank == 0;
  const std::string table = cfg.string("train", "table");
  const std::vector<std::string> in_names = split_list(cfg.string("train", "inputs"));
  const std::vector<std::string> out_names = split_list(cfg.string("train", "outputs"));
  if (in_names.empty() || out_names.empty())
    throw InputError(cfg.where("train", "inputs") + ": give at least one input and one output");
  // Every rank reads the (small) table itself: no broadcast needed, the same rows everywhere.
  const TableColumns in = read_results_columns(table, in_names);
  const TableColumns out = read_results_columns(table, out_names);
  const long n = static_cast<long>(in.values.rows());
  TrainSettings s;
  s.optimizer = cfg.string("train", "optimizer");
  s.learning_rate = cfg.real("train", "learning_rate");
  s.l2 = cfg.real("train", "l2");
  s.epochs = static_cast<long>(cfg.integer("train", "epochs"));
  const int hidden = static_cast<int>(cfg.integer("train", "hidden"));
  const auto seed = static_cast<std::uint64_t>(cfg.integer("train", "seed"));
  // The split: rows in a seeded shuffle (raw engine output, the same everywhere); the first
  // test_fraction of them are the test rows.
  std::vector<long> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), 0L);
  std::mt19937_64 rng(seed);
  for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
  const auto n_test = static_cast<std::size_t>(
      std::llround(cfg.real("train", "test_fraction") * static_cast<double>(n)));
  std::vector<long> test(order.begin(), order.begin() + static_cast<long>(n_test));
  std::vector<long> train(order.begin() + static_cast<long>(n_test), order.end());
  std::sort(test.begin(), test.end());
  std::sort(train.begin(), train.end());
  if (static_cast<long>(train.size()) < 2)
    throw InputError(
        fmt::format("{}: {} finished rows leave {} for training", table, n, train.size()));
  if (root && !ctx.quiet)
    std::printf("pstac: train: %ld rows of %s (%zu train, %zu test), %zu inputs, %zu outputs, %d "
                "hidden units, %s, %ld epochs on %d rank(s)\n",
                n, table.c_str(), train.size(), test.size(), in_names.size(), out_names.size(),
                hidden, s.optimizer.c_str(), s.epochs, nranks);
  Fitted f = fit(in, out, train, s, hidden, seed, ctx.comm);
  f.model.source = table;
  nlohmann::json report;
  report["study"] = "train";
  report["table"] = table;
  report["rows"] = n;
  report["train_rows"] = train.size();
  report["test_rows"] = test.size();
  report["ranks"] = nranks;
  report["settings"] = {
      {"hidden", hidden}, {"optimizer", s.optimizer}, {"learning_rate", s.learning_rate},
      {"l2", s.l2},       {"epochs", s.epochs},       {"seed", seed}};
  report["final_loss"] = f.report.loss;
  report["seconds"] = f.report.seconds;
  report["seconds_per_epoch"] = f.report.seconds_per_epoch;
  report["train_errors"] = errors(f.model, in, out, train);
  report["test_errors"] = errors(f.model, in, out, test);
  // k-fold cross-validation over all rows: each fold held out once.
  if (const long k = static_cast<long>(cfg.integer("train", "folds")); k >= 2) {
    if (k > n) throw InputError(cfg.where("train", "folds") + ": more folds than rows");
    nlohmann::json folds = nlohmann::json::array();
    for (long fold = 0; fold < k; ++fold) {
      std::vector<long> hold, rest;
      for (std::size_t i = 0; i < order.size(); ++i)
        (static_cast<long>(i) % k == fold ? hold : rest).push_back(order[i]);
      const Fitted g = fit(in, out, rest, s, hidden, seed, ctx.comm);
      folds.push_back(errors(g.model, in, out, hold));
    }
    report["cross_validation"] = folds;
  }
  if (root) {
    const std::filesystem::path dir = cfg.string("output", "dir");
    std::filesystem::create_directories(dir);
    io::write_text_atomic(dir / "config.ini", cfg.effective_ini());
    f.model.save((dir / "model.json").string());
    io::write_json_atomic(dir / "train.json", report);
    // Every row with its set (train/test), the true outputs and the predictions.
    const Eigen::MatrixXd p = f.model.predict(in.values);
    std::string csv = "row,set";
    for (std::size_t c = 0; c < in.names.size(); ++c)
      csv += "," + in.names[c] + (in.units[c].empty() ? "" : " [" + in.units[c] + "]");
    for (std::size_t c = 0; c < out.names.size(); ++c) {
      const std::string u = out.units[c].empty() ? "" : " [" + out.units[c] + "]";
      csv += "," + out.names[c] + u + "," + out.names[c] + "_predicted" + u;
    }
    csv += "\n";
    for (long i = 0; i < n; ++i) {
      csv += fmt::format("{},{}", i + 1,
                         std::binary_search(test.begin(), test.end(), i) ? "test" : "train");
      for (Eigen::Index c = 0; c < in.values.cols(); ++c)
        csv += fmt::format(",{:.10g}", in.values(i, c));
      for (Eigen::Index c = 0; c < out.values.cols(); ++c)
        csv += fmt::format(",{:.10g},{:.10g}", out.values(i, c), p(i, c));
      csv += "\n";
    }
    io::write_text_atomic(dir / "predictions.csv", csv);
    if (!ctx.nested) {
      for (const std::string& o : out_names) {
        const auto& te = report["test_errors"];
        std::printf("pstac: train: %s: N-RMS %.3g %% (train), %s (test)\n", o.c_str(),
                    report["train_errors"][o]["nrms_percent"].get<double>(),
                    te.contains(o)
                        ? fmt::format("{:.3g} %, R {:.4f}", te[o]["nrms_percent"].get<double>(),
                                      te[o]["r"].get<double>())
                              .c_str()
                        : "no test rows");
      }
      std::printf("pstac: train: %.3g s (%.3g ms per epoch on %d rank(s)); model %s\n",
                  f.report.seconds, 1e3 * f.report.seconds_per_epoch, nranks,
                  (dir / "model.json").c_str());
    }
  }
  return 0;
}

int predict_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const SurrogateModel m = SurrogateModel::load(cfg.string("predict", "model"));
  const bool has_at = !trim_text(cfg.string("predict", "at")).empty();
  const bool has_grid = !trim_text(cfg.string("predict", "grid")).empty();
  if (has_at == has_grid)
    throw InputError(cfg.source_file() + ": [predict] needs either `at` or `grid`");
  const Eigen::MatrixXd x = has_at ? point_inputs(cfg, m) : grid_inputs(cfg, m);
  const Eigen::MatrixXd y = m.predict(x);
  if (rank == 0) {
    const std::filesystem::path dir = cfg.string("output", "dir");
    std::filesystem::create_directories(dir);
    std::string csv;
    for (std::size_t c = 0; c < m.inputs.size(); ++c) csv += (c ? "," : "") + m.inputs[c];
    for (const auto& o : m.outputs) csv += "," + o;
    csv += "\n";
    for (Eigen::Index p = 0; p < x.rows(); ++p) {
      std::string line;
      for (Eigen::Index c = 0; c < x.cols(); ++c)
        line += fmt::format("{}{:.10g}", c ? "," : "", x(p, c));
      for (Eigen::Index c = 0; c < y.cols(); ++c) line += fmt::format(",{:.10g}", y(p, c));
      csv += line + "\n";
      if (!ctx.nested && has_at) std::printf("pstac: predict: %s\n", line.c_str());
    }
    io::write_text_atomic(dir / "predictions.csv", csv);
    if (!ctx.nested && has_grid)
      std::printf("pstac: predict: %lld grid points in %s\n", static_cast<long long>(x.rows()),
                  (dir / "predictions.csv").c_str());
  }
  return 0;
}

} // namespace pstac::studies
