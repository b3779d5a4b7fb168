#include "cfd/flow_record.hpp"

#include <numbers>

namespace pstac::cfd {

namespace {
constexpr std::size_t kSolverColumns = 8; // step .. kinetic_energy
} // namespace

FlowRecord::FlowRecord(const FlowCase& fc, const FlowSolver& flow, const io::RunDirectory& dir)
    : fc_(fc), flow_(flow) {
  columns_ = {{"step", ""},
              {"time", "s"},
              {"dt", "s"},
              {"pressure_iterations", ""},
              {"pressure_residual", ""},
              {"max_change_rate", "m/s2"},
              {"max_divergence", "m/s"},
              {"kinetic_energy", "J"}};
  const bool coefficients = fc.reference_speed > 0.0 && fc.reference_length > 0.0;
  for (const BodySpec& b : fc.bodies) {
    for (const char* q : {"fx", "fy", "fz"}) columns_.push_back({b.name + "_" + q, "N"});
    columns_.push_back({b.name + "_torque_z", "N m"});
    // Where the body is and how fast its centre moves (a moving or force-controlled body).
    for (const char* q : {"x", "y", "z"}) columns_.push_back({b.name + "_" + q, "m"});
    for (const char* q : {"vx", "vy", "vz"}) columns_.push_back({b.name + "_" + q, "m/s"});
    if (coefficients) {
      columns_.push_back({b.name + "_cd", ""});
      columns_.push_back({b.name + "_cl", ""});
    }
  }
  for (const ProbePoint& p : fc.points) {
    columns_.push_back({p.name + "_p", "Pa"});
    for (const char* q : {"u", "v", "w"}) columns_.push_back({p.name + "_" + q, "m/s"});
    points_.push_back(p.at);
  }
  const FluidGrid& g = flow.layout().grid();
  const double D = fc.reference_length;
  const double area = g.dims() == 2 ? D * (g.hi(2) - g.lo(2)) : 0.25 * std::numbers::pi * D * D;
  if (coefficients)
    coef_scale_ = 2.0 / (fc.density * fc.reference_speed * fc.reference_speed * area);
  if (dir.is_root())
    writer_ = std::make_unique<io::TimeSeriesWriter>(dir.timeseries_csv(), columns_);
}

void FlowRecord::append(const StepStats& st, double dt) {
  std::vector<double> row{static_cast<double>(flow_.steps()),
                          flow_.time(),
                          dt,
                          static_cast<double>(st.solve.iterations),
                          st.solve.residual,
                          st.change / dt,
                          st.divergence,
                          flow_.kinetic_energy() * fc_.density};
  for (std::size_t b = 0; b < flow_.body_loads().size(); ++b) {
    const BodyLoad& l = flow_.body_loads()[b];
    const ImmersedBody& body = flow_.bodies()[b];
    const Vec3 f = l.force * fc_.density;
    row.insert(row.end(), {f.x, f.y, f.z, l.torque.z * fc_.density});
    row.insert(row.end(), {body.centre.x, body.centre.y, body.centre.z, body.velocity.x,
                           body.velocity.y, body.velocity.z});
    if (coef_scale_ > 0.0) row.insert(row.end(), {coef_scale_ * f.x, coef_scale_ * f.y});
  }
  for (const auto& v : sample_points(flow_, points_))
    row.insert(row.end(), {fc_.density * v[3], v[0], v[1], v[2]});
  if (writer_) writer_->append(row);
  last_ = std::move(row);
}

void FlowRecord::close() {
  if (writer_) writer_->close();
}

std::vector<std::pair<std::string, double>> FlowRecord::last_observations() const {
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t c = kSolverColumns; c < columns_.size() && c < last_.size(); ++c)
    out.emplace_back(columns_[c].name, last_[c]);
  return out;
}

} // namespace pstac::cfd
