#include "studies/surrogate_model.hpp"

#include "core/error.hpp"
#include "io/summary_json.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

namespace pstac::studies {

namespace {

nlohmann::json vec(const Eigen::VectorXd& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

Eigen::VectorXd vec(const nlohmann::json& j) {
  const std::vector<double> v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

} // namespace

Eigen::MatrixXd SurrogateModel::predict(const Eigen::MatrixXd& inputs_rows) const {
  return output_scaling.from_unit(network.predict(input_scaling.to_unit(inputs_rows)));
}

void SurrogateModel::save(const std::string& path) const {
  nlohmann::json j;
  j["format"] = "pstac surrogate 1";
  j["kind"] = "sigmoid network, one hidden layer, linear output";
  j["source"] = source;
  j["inputs"] = inputs;
  j["input_units"] = input_units;
  j["outputs"] = outputs;
  j["output_units"] = output_units;
  j["hidden"] = network.hidden();
  j["input_scaling"] = {{"lo", vec(input_scaling.lo)}, {"hi", vec(input_scaling.hi)}};
  j["output_scaling"] = {{"lo", vec(output_scaling.lo)}, {"hi", vec(output_scaling.hi)}};
  j["parameters"] = vec(network.parameters());
  io::write_json_atomic(path, j);
}

SurrogateModel SurrogateModel::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the surrogate model");
  SurrogateModel m;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("format", "") != "pstac surrogate 1")
      throw InputError(path + ": not a pstac surrogate model (format 'pstac surrogate 1')");
    m.source = j.value("source", "");
    m.inputs = j.at("inputs").get<std::vector<std::string>>();
    m.input_units = j.at("input_units").get<std::vector<std::string>>();
    m.outputs = j.at("outputs").get<std::vector<std::string>>();
    m.output_units = j.at("output_units").get<std::vector<std::string>>();
    m.input_scaling = {vec(j.at("input_scaling").at("lo")), vec(j.at("input_scaling").at("hi"))};
    m.output_scaling = {vec(j.at("output_scaling").at("lo")), vec(j.at("output_scaling").at("hi"))};
    const int hidden = j.at("hidden").get<int>();
    const auto ni = static_cast<int>(m.inputs.size()), no = static_cast<int>(m.outputs.size());
    m.network = SigmoidNetwork(ni, hidden, no, 0);
    const Eigen::VectorXd p = vec(j.at("parameters"));
    if (p.size() != m.network.parameters().size() || m.input_scaling.lo.size() != ni ||
        m.output_scaling.lo.size() != no)
      throw InputError(path + ": the parameter or scaling sizes do not match the inputs, "
                              "outputs and hidden units");
    m.network.set_parameters(p);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + e.what());
  }
  return m;
}

} // namespace pstac::studies
