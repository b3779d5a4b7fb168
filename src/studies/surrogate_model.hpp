// A trained surrogate as a file (model.json): the columns it maps (names and units), their
// scalings and the network's parameters; what `scenario = predict` loads.
#pragma once

#include "studies/surrogate_network.hpp"

#include <string>
#include <vector>

namespace pstac::studies {

struct SurrogateModel {
  std::vector<std::string> inputs, input_units, outputs, output_units;
  ColumnScaling input_scaling, output_scaling;
  SigmoidNetwork network;
  std::string source; // the table it was trained on

  // Predictions for rows of inputs in the table's units (SI for a farm's table).
  Eigen::MatrixXd predict(const Eigen::MatrixXd& inputs_rows) const;
  void save(const std::string& path) const; // JSON, written atomically
  // Throws InputError naming the file for a missing or inconsistent field.
  static SurrogateModel load(const std::string& path);
};

} // namespace pstac::studies
