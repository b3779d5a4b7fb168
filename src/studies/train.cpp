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
#include "studies/results_table.hpp"
#include "studies/surrogate_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>

namespace pstac::studies {

namespace {

using config::Dim;
using config::Type;

config::Schema make_train_schema() {
  config::Schema s;
  s.scenario = "train";
  s.help = "Study: a surrogate (the thesis' network of table 7.4, or a Gaussian process) fitted "
           "to a results table.";
  auto& t = s.section("train");
  t.help = "The table, its columns and the network and training settings.";
  t.keys = {
      config::required(config::existing_file("table", "Results table (a farm's results.csv).")),
      config::required(
          config::key("inputs", Type::String, Dim::None, "", "Input columns, comma-separated.")),
      config::required(
          config::key("outputs", Type::String, Dim::None, "", "Output columns, comma-separated.")),
      config::key("also_tables", Type::String, Dim::None, "",
                  "More results tables with the same columns, comma-separated, relative to this "
                  "file (e.g. the farm of points an active-learning step proposed)."),
      config::choice("model", {"network", "gp"}, "network",
                     "network: the thesis' sigmoid network; gp: a Gaussian process per output "
                     "(Matern 5/2, hyper-parameters by marginal likelihood) with an "
                     "uncertainty on each prediction, for small designs."),
      config::key("hidden", Type::Integer, Dim::None, "200",
                  "Sigmoid units of the hidden layer (thesis: 200).", 1, 1e5),
      config::choice("optimizer", {"adam", "gd", "lbfgs"}, "adam",
                     "adam; gd: plain full-batch gradient descent (the thesis'); lbfgs: "
                     "full-batch L-BFGS (LBFGS++), epochs bounding its iterations."),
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

struct FitSettings {
  std::string model; // network or gp
  TrainSettings train;
  int hidden = 200;
  std::uint64_t seed = 1;
};

Fitted fit(const TableColumns& in, const TableColumns& out, const std::vector<long>& train,
           const FitSettings& s, MPI_Comm comm) {
  Fitted f;
  const Eigen::MatrixXd x = rows_of(in.values, train), t = rows_of(out.values, train);
  f.model.input_scaling = ColumnScaling::fit(x);
  f.model.output_scaling = ColumnScaling::fit(t);
  const Eigen::MatrixXd xu = f.model.input_scaling.to_unit(x);
  const Eigen::MatrixXd tu = f.model.output_scaling.to_unit(t);
  f.model.kind = s.model;
  if (s.model == "gp") {
    // Small designs: every rank fits the same processes (the same operations, the same bits).
    const auto t0 = std::chrono::steady_clock::now();
    for (Eigen::Index c = 0; c < tu.cols(); ++c)
      f.model.gps.push_back(GaussianProcess::fit(xu, tu.col(c)));
    f.report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  } else {
    f.model.network =
        SigmoidNetwork(static_cast<int>(x.cols()), s.hidden, static_cast<int>(t.cols()), s.seed);
    f.report = train_network(f.model.network, xu, tu, s.train, comm);
  }
  f.model.inputs = in.names;
  f.model.input_units = in.units;
  f.model.outputs = out.names;
  f.model.output_units = out.units;
  return f;
}

// N-RMS % and R of each output on some rows.
// N-RMS % and R of each output from predictions p of the true rows t.
nlohmann::json errors_of(const Eigen::MatrixXd& p, const Eigen::MatrixXd& t,
                         const TableColumns& out) {
  nlohmann::json j = nlohmann::json::object();
  if (t.rows() < 2) return j;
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

nlohmann::json errors(const SurrogateModel& m, const TableColumns& in, const TableColumns& out,
                      const std::vector<long>& idx) {
  if (idx.size() < 2) return nlohmann::json::object();
  return errors_of(m.predict(rows_of(in.values, idx)), rows_of(out.values, idx), out);
}

} // namespace

const config::Schema& train_schema() {
  static const config::Schema schema = make_train_schema();
  return schema;
}

namespace {

// The rows the study learns from: the input and output columns of the table and of
// also_tables (relative to the config file), read by every rank (no broadcast needed).
struct TrainData {
  std::vector<std::string> tables, in_names, out_names;
  TableColumns in, out;
  long rows() const { return static_cast<long>(in.values.rows()); }
};

TrainData read_train_data(const config::Config& cfg) {
  TrainData d;
  d.in_names = split_list(cfg.string("train", "inputs"));
  d.out_names = split_list(cfg.string("train", "outputs"));
  if (d.in_names.empty() || d.out_names.empty())
    throw InputError(cfg.where("train", "inputs") + ": give at least one input and one output");
  d.tables = {cfg.string("train", "table")};
  const std::filesystem::path here = std::filesystem::path(cfg.source_file()).parent_path();
  for (const std::string& t : split_list(cfg.string("train", "also_tables"))) {
    const std::filesystem::path p =
        std::filesystem::path(t).is_absolute() ? std::filesystem::path(t) : here / t;
    if (!std::filesystem::exists(p))
      throw InputError(cfg.where("train", "also_tables") + ": no file '" + p.string() + "'");
    d.tables.push_back(p.string());
  }
  d.in = read_results_columns(d.tables[0], d.in_names);
  d.out = read_results_columns(d.tables[0], d.out_names);
  for (std::size_t k = 1; k < d.tables.size(); ++k) {
    append_rows(d.in, read_results_columns(d.tables[k], d.in_names), d.tables[k]);
    append_rows(d.out, read_results_columns(d.tables[k], d.out_names), d.tables[k]);
  }
  return d;
}

FitSettings fit_settings(const config::Config& cfg) {
  FitSettings s;
  s.model = cfg.string("train", "model");
  s.train.optimizer = cfg.string("train", "optimizer");
  s.train.learning_rate = cfg.real("train", "learning_rate");
  s.train.l2 = cfg.real("train", "l2");
  s.train.epochs = static_cast<long>(cfg.integer("train", "epochs"));
  s.hidden = static_cast<int>(cfg.integer("train", "hidden"));
  s.seed = static_cast<std::uint64_t>(cfg.integer("train", "seed"));
  return s;
}

// The split: rows in a seeded shuffle (raw engine output, the same everywhere); the first
// test_fraction of them are the test rows. `order` is the shuffle (the folds cut it too).
struct Split {
  std::vector<long> order, train, test;
};

Split split_rows(const config::Config& cfg, long n, std::uint64_t seed, const std::string& table) {
  Split sp;
  sp.order.resize(static_cast<std::size_t>(n));
  std::iota(sp.order.begin(), sp.order.end(), 0L);
  std::mt19937_64 rng(seed);
  for (std::size_t i = sp.order.size(); i > 1; --i) std::swap(sp.order[i - 1], sp.order[rng() % i]);
  const auto n_test =
      static_cast<long>(std::llround(cfg.real("train", "test_fraction") * static_cast<double>(n)));
  sp.test.assign(sp.order.begin(), sp.order.begin() + n_test);
  sp.train.assign(sp.order.begin() + n_test, sp.order.end());
  std::sort(sp.test.begin(), sp.test.end());
  std::sort(sp.train.begin(), sp.train.end());
  if (static_cast<long>(sp.train.size()) < 2)
    throw InputError(
        fmt::format("{}: {} finished rows leave {} for training", table, n, sp.train.size()));
  return sp;
}

// train.json's description of the fitted model: the GP's hyper-parameters per output or the
// network's settings and training.
void describe_fit(nlohmann::json& report, const Fitted& f, const FitSettings& s,
                  const std::vector<std::string>& out_names) {
  report["seconds"] = f.report.seconds;
  if (s.model == "gp") {
    // Per output: the fitted hyper-parameters, length scales in units of half the input's range.
    for (std::size_t c = 0; c < f.model.gps.size(); ++c) {
      const GaussianProcessHyper& h = f.model.gps[c].hyper();
      report["processes"][out_names[c]] = {
          {"length_scales",
           std::vector<double>(h.length.data(), h.length.data() + h.length.size())},
          {"signal_variance", h.signal},
          {"noise_variance", h.noise},
          {"log_marginal_likelihood", f.model.gps[c].log_marginal_likelihood()}};
    }
    return;
  }
  report["settings"] = {{"hidden", s.hidden},
                        {"optimizer", s.train.optimizer},
                        {"learning_rate", s.train.learning_rate},
                        {"l2", s.train.l2},
                        {"epochs", s.train.epochs},
                        {"seed", s.seed}};
  report["final_loss"] = f.report.loss;
  report["epochs_run"] = f.report.epochs;
  report["seconds_per_epoch"] = f.report.seconds_per_epoch;
}

// k-fold cross-validation over all rows: each fold held out once. Besides each fold's errors,
// the held-out predictions of all folds together (one row per fold, as leave-one-out with
// folds = rows, still gives an estimate).
void cross_validate(const config::Config& cfg, const TrainData& d, const Split& sp,
                    const FitSettings& s, MPI_Comm comm, nlohmann::json& report) {
  const long k = static_cast<long>(cfg.integer("train", "folds"));
  if (k < 2) return;
  if (k > d.rows()) throw InputError(cfg.where("train", "folds") + ": more folds than rows");
  nlohmann::json folds = nlohmann::json::array();
  Eigen::MatrixXd pooled(d.out.values.rows(), d.out.values.cols());
  for (long fold = 0; fold < k; ++fold) {
    std::vector<long> hold, rest;
    for (std::size_t i = 0; i < sp.order.size(); ++i)
      (static_cast<long>(i) % k == fold ? hold : rest).push_back(sp.order[i]);
    const Fitted g = fit(d.in, d.out, rest, s, comm);
    folds.push_back(errors(g.model, d.in, d.out, hold));
    const Eigen::MatrixXd p = g.model.predict(rows_of(d.in.values, hold));
    for (std::size_t r = 0; r < hold.size(); ++r)
      pooled.row(hold[r]) = p.row(static_cast<Eigen::Index>(r));
  }
  report["cross_validation"] = folds;
  report["cross_validation_pooled"] = errors_of(pooled, d.out.values, d.out);
}

// predictions.csv: every row with its set (train/test), the true outputs and the predictions.
std::string predictions_csv(const TrainData& d, const Split& sp, const SurrogateModel& m) {
  const Eigen::MatrixXd p = m.predict(d.in.values);
  std::string csv = "row,set";
  for (std::size_t c = 0; c < d.in.names.size(); ++c)
    csv += "," + d.in.names[c] + (d.in.units[c].empty() ? "" : " [" + d.in.units[c] + "]");
  for (std::size_t c = 0; c < d.out.names.size(); ++c) {
    const std::string u = d.out.units[c].empty() ? "" : " [" + d.out.units[c] + "]";
    csv += "," + d.out.names[c] + u + "," + d.out.names[c] + "_predicted" + u;
  }
  csv += "\n";
  for (long i = 0; i < d.rows(); ++i) {
    csv += fmt::format("{},{}", i + 1,
                       std::binary_search(sp.test.begin(), sp.test.end(), i) ? "test" : "train");
    for (Eigen::Index c = 0; c < d.in.values.cols(); ++c)
      csv += fmt::format(",{:.10g}", d.in.values(i, c));
    for (Eigen::Index c = 0; c < d.out.values.cols(); ++c)
      csv += fmt::format(",{:.10g},{:.10g}", d.out.values(i, c), p(i, c));
    csv += "\n";
  }
  return csv;
}

// The errors per output (and a warning for an output the design does not resolve), then the
// time and where the model is.
void print_results(const nlohmann::json& report, const TrainData& d, const Fitted& f,
                   const FitSettings& s, long folds, int nranks,
                   const std::filesystem::path& model) {
  for (const std::string& o : d.out_names) {
    const auto& te = report["test_errors"];
    std::printf("pstac: train: %s: N-RMS %.3g %% (train), %s (test)\n", o.c_str(),
                report["train_errors"][o]["nrms_percent"].get<double>(),
                te.contains(o)
                    ? fmt::format("{:.3g} %, R {:.4f}", te[o]["nrms_percent"].get<double>(),
                                  te[o]["r"].get<double>())
                          .c_str()
                    : "no test rows");
    if (!report.contains("cross_validation_pooled")) continue;
    const double r = report["cross_validation_pooled"][o]["r"].get<double>();
    std::printf("pstac: train: %s: %ld-fold cross-validation N-RMS %.3g %%, R %.4f\n", o.c_str(),
                folds, report["cross_validation_pooled"][o]["nrms_percent"].get<double>(), r);
    // Held-out predictions that hardly follow the data: the design does not resolve this
    // output (its variation is of the order of the runs' own scatter).
    if (!(r > 0.5))
      std::printf("pstac: train: warning: %s: held-out predictions barely follow the data (R "
                  "%.2f); a map of it shows scatter, not a trend; replicates (a factor "
                  "simulation.seed) would measure the scatter\n",
                  o.c_str(), r);
  }
  if (s.model == "gp")
    std::printf("pstac: train: %.3g s; model %s\n", f.report.seconds, model.c_str());
  else
    std::printf("pstac: train: %.3g s (%.3g ms per epoch on %d rank(s)); model %s\n",
                f.report.seconds, 1e3 * f.report.seconds_per_epoch, nranks, model.c_str());
}

} // namespace

// The study as phases: read the tables, split the rows, fit, judge (held-out rows and folds),
// write and print.
int train_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  int rank = 0, nranks = 1;
  MPI_Comm_rank(ctx.comm, &rank);
  MPI_Comm_size(ctx.comm, &nranks);
  const TrainData d = read_train_data(cfg);
  const FitSettings s = fit_settings(cfg);
  const Split sp = split_rows(cfg, d.rows(), s.seed, d.tables[0]);
  if (rank == 0 && !ctx.quiet)
    std::printf("pstac: train: %ld rows of %s (%zu train, %zu test), %zu inputs, %zu outputs, "
                "%s on %d rank(s)\n",
                d.rows(), fmt::format("{}", fmt::join(d.tables, ", ")).c_str(), sp.train.size(),
                sp.test.size(), d.in_names.size(), d.out_names.size(),
                s.model == "gp" ? "Gaussian process (Matern 5/2)"
                                : fmt::format("{} hidden units, {}, {} epochs", s.hidden,
                                              s.train.optimizer, s.train.epochs)
                                      .c_str(),
                nranks);
  Fitted f = fit(d.in, d.out, sp.train, s, ctx.comm);
  f.model.sources = d.tables;
  nlohmann::json report;
  report["study"] = "train";
  report["table"] = d.tables[0];
  report["tables"] = d.tables;
  report["model"] = s.model;
  report["rows"] = d.rows();
  report["train_rows"] = sp.train.size();
  report["test_rows"] = sp.test.size();
  report["ranks"] = nranks;
  describe_fit(report, f, s, d.out_names);
  report["train_errors"] = errors(f.model, d.in, d.out, sp.train);
  report["test_errors"] = errors(f.model, d.in, d.out, sp.test);
  cross_validate(cfg, d, sp, s, ctx.comm, report);
  if (rank != 0) return 0;
  const std::filesystem::path dir = cfg.string("output", "dir");
  std::filesystem::create_directories(dir);
  io::write_text_atomic(dir / "config.ini", cfg.effective_ini());
  f.model.save((dir / "model.json").string());
  io::write_json_atomic(dir / "train.json", report);
  io::write_text_atomic(dir / "predictions.csv", predictions_csv(d, sp, f.model));
  if (!ctx.nested)
    print_results(report, d, f, s, static_cast<long>(cfg.integer("train", "folds")), nranks,
                  dir / "model.json");
  return 0;
}

} // namespace pstac::studies
