// A trained surrogate as a file (model.json): the columns it maps (names and units), their
// scalings and either the network's parameters or one Gaussian process per output; what
// `scenario = predict` loads.
#pragma once

#include "studies/gaussian_process.hpp"
#include "studies/surrogate_network.hpp"

#include <string>
#include <vector>

namespace pstac::studies {

struct SurrogateModel {
  std::vector<std::string> inputs, input_units, outputs, output_units;
  ColumnScaling input_scaling, output_scaling;
  std::string kind = "network";     // "network" or "gp"
  SigmoidNetwork network;           // kind network
  std::vector<GaussianProcess> gps; // kind gp: one per output, on the scaled columns
  std::vector<std::string> sources; // the tables it was trained on

  bool has_uncertainty() const { return kind == "gp"; }
  // Predictions for rows of inputs in the table's units (SI for a farm's table).
  Eigen::MatrixXd predict(const Eigen::MatrixXd& inputs_rows) const;
  // The same with the predictive standard deviation of each output (NaN for a network).
  Eigen::MatrixXd predict(const Eigen::MatrixXd& inputs_rows, Eigen::MatrixXd& sd) const;
  // Kind gp: the same model conditioned also on these input rows, each at its own predicted
  // mean (the means stay, the uncertainty around the rows shrinks: active learning's
  // "kriging believer").
  SurrogateModel believing(const Eigen::MatrixXd& inputs_rows) const;
  void save(const std::string& path) const; // JSON, written atomically
  // Throws InputError naming the file for a missing or inconsistent field.
  static SurrogateModel load(const std::string& path);
};

} // namespace pstac::studies
