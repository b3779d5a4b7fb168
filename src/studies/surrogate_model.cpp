#include "studies/surrogate_model.hpp"

#include "core/error.hpp"
#include "io/summary_json.hpp"

#include <cmath>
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
  Eigen::MatrixXd sd;
  return predict(inputs_rows, sd);
}

Eigen::MatrixXd SurrogateModel::predict(const Eigen::MatrixXd& inputs_rows,
                                        Eigen::MatrixXd& sd) const {
  const Eigen::MatrixXd u = input_scaling.to_unit(inputs_rows);
  const auto no = static_cast<Eigen::Index>(outputs.size());
  sd = Eigen::MatrixXd::Constant(u.rows(), no, std::nan(""));
  if (kind != "gp") return output_scaling.from_unit(network.predict(u));
  Eigen::MatrixXd mean(u.rows(), no);
  for (Eigen::Index c = 0; c < no; ++c) {
    Eigen::VectorXd m, s;
    gps[static_cast<std::size_t>(c)].predict(u, m, s);
    mean.col(c) = m;
    // The scaling is affine: a standard deviation scales by half the column's range.
    sd.col(c) = s * (0.5 * (output_scaling.hi(c) - output_scaling.lo(c)));
  }
  return output_scaling.from_unit(mean);
}

SurrogateModel SurrogateModel::believing(const Eigen::MatrixXd& inputs_rows) const {
  SurrogateModel m = *this;
  const Eigen::MatrixXd u = input_scaling.to_unit(inputs_rows);
  for (std::size_t c = 0; c < gps.size(); ++c) {
    const GaussianProcess& g = gps[c];
    Eigen::VectorXd mean, sd;
    g.predict(u, mean, sd);
    Eigen::MatrixXd x(g.x().rows() + u.rows(), g.x().cols());
    x << g.x(), u;
    Eigen::VectorXd y(g.y().size() + mean.size());
    y << g.y(), mean;
    m.gps[c] = GaussianProcess(x, y, g.hyper());
  }
  return m;
}

void SurrogateModel::save(const std::string& path) const {
  nlohmann::json j;
  j["format"] = "pstac surrogate 1";
  j["kind"] = kind;
  j["sources"] = sources;
  j["inputs"] = inputs;
  j["input_units"] = input_units;
  j["outputs"] = outputs;
  j["output_units"] = output_units;
  j["input_scaling"] = {{"lo", vec(input_scaling.lo)}, {"hi", vec(input_scaling.hi)}};
  j["output_scaling"] = {{"lo", vec(output_scaling.lo)}, {"hi", vec(output_scaling.hi)}};
  if (kind == "gp") {
    // The scaled training rows and, per output, the hyper-parameters and scaled targets: the
    // factorisation is recomputed on load.
    j["description"] = "Gaussian process per output, Matern 5/2 kernel, scaled columns";
    nlohmann::json rows = nlohmann::json::array();
    const Eigen::MatrixXd& x = gps.front().x();
    for (Eigen::Index i = 0; i < x.rows(); ++i)
      rows.push_back(vec(Eigen::VectorXd(x.row(i).transpose())));
    j["training_inputs"] = rows;
    nlohmann::json per = nlohmann::json::array();
    for (const GaussianProcess& g : gps)
      per.push_back({{"length", vec(g.hyper().length)},
                     {"signal", g.hyper().signal},
                     {"noise", g.hyper().noise},
                     {"log_marginal_likelihood", g.log_marginal_likelihood()},
                     {"targets", vec(g.y())}});
    j["processes"] = per;
  } else {
    j["description"] = "sigmoid network, one hidden layer, linear output";
    j["hidden"] = network.hidden();
    j["parameters"] = vec(network.parameters());
  }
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
    m.kind = j.value("kind", "network");
    if (m.kind != "network" && m.kind != "gp")
      throw InputError(path + ": unknown surrogate kind '" + m.kind + "' (network or gp)");
    if (j.contains("sources")) m.sources = j.at("sources").get<std::vector<std::string>>();
    m.inputs = j.at("inputs").get<std::vector<std::string>>();
    m.input_units = j.at("input_units").get<std::vector<std::string>>();
    m.outputs = j.at("outputs").get<std::vector<std::string>>();
    m.output_units = j.at("output_units").get<std::vector<std::string>>();
    m.input_scaling = {vec(j.at("input_scaling").at("lo")), vec(j.at("input_scaling").at("hi"))};
    m.output_scaling = {vec(j.at("output_scaling").at("lo")), vec(j.at("output_scaling").at("hi"))};
    const auto ni = static_cast<int>(m.inputs.size()), no = static_cast<int>(m.outputs.size());
    if (m.input_scaling.lo.size() != ni || m.output_scaling.lo.size() != no)
      throw InputError(path + ": the scaling sizes do not match the inputs and outputs");
    if (m.kind == "gp") {
      const auto& rows = j.at("training_inputs");
      Eigen::MatrixXd x(static_cast<Eigen::Index>(rows.size()), ni);
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const Eigen::VectorXd r = vec(rows[i]);
        if (r.size() != ni) throw InputError(path + ": a training row has the wrong size");
        x.row(static_cast<Eigen::Index>(i)) = r.transpose();
      }
      const auto& per = j.at("processes");
      if (static_cast<int>(per.size()) != no)
        throw InputError(path + ": one process per output expected");
      for (const auto& g : per) {
        GaussianProcessHyper h;
        h.length = vec(g.at("length"));
        h.signal = g.at("signal").get<double>();
        h.noise = g.at("noise").get<double>();
        const Eigen::VectorXd y = vec(g.at("targets"));
        if (h.length.size() != ni || y.size() != x.rows())
          throw InputError(path + ": a process's sizes do not match the inputs and rows");
        m.gps.emplace_back(x, y, h);
      }
    } else {
      m.network = SigmoidNetwork(ni, j.at("hidden").get<int>(), no, 0);
      const Eigen::VectorXd p = vec(j.at("parameters"));
      if (p.size() != m.network.parameters().size())
        throw InputError(path + ": the parameter count does not match the inputs, outputs and "
                                "hidden units");
      m.network.set_parameters(p);
    }
  } catch (const InputError&) {
    throw;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": " + e.what());
  } catch (const std::runtime_error& e) { // a process that cannot be factorised
    throw InputError(path + ": " + e.what());
  }
  return m;
}

} // namespace pstac::studies
