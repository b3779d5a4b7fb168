#include "mesh/motion_table.hpp"

#include "core/error.hpp"
#include "io/csv_read.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace pstac::mesh {

PiecewiseLinear::PiecewiseLinear(std::vector<double> t, std::vector<double> y)
    : t_(std::move(t)), y_(std::move(y)) {
  if (t_.empty() || t_.size() != y_.size())
    throw InputError("piecewise-linear table needs as many values as times, at least one");
  cum_.assign(t_.size(), 0.0);
  for (std::size_t k = 1; k < t_.size(); ++k) {
    if (!(t_[k] > t_[k - 1])) throw InputError("table times must increase strictly");
    cum_[k] = cum_[k - 1] + 0.5 * (y_[k - 1] + y_[k]) * (t_[k] - t_[k - 1]);
  }
  at_zero_ = from_first(0.0);
}

double PiecewiseLinear::value(double t) const {
  if (t <= t_.front()) return y_.front();
  if (t >= t_.back()) return y_.back();
  const std::size_t k = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1;
  const double s = (t - t_[k]) / (t_[k + 1] - t_[k]);
  return y_[k] + (y_[k + 1] - y_[k]) * s;
}

double PiecewiseLinear::from_first(double t) const {
  if (t <= t_.front()) return y_.front() * (t - t_.front());
  if (t >= t_.back()) return cum_.back() + y_.back() * (t - t_.back());
  const std::size_t k = std::upper_bound(t_.begin(), t_.end(), t) - t_.begin() - 1;
  return cum_[k] + 0.5 * (y_[k] + value(t)) * (t - t_[k]);
}

double PiecewiseLinear::integral(double t) const {
  return from_first(t) - at_zero_;
}

namespace {

std::string lower_trimmed(const std::string& s) {
  std::string out;
  for (char c : s)
    if (!std::isspace(static_cast<unsigned char>(c)))
      out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

} // namespace

std::vector<MotionTableRow> read_motion_table(const std::string& path) {
  io::CsvReadOptions opt;
  opt.header = true;
  opt.finite_only = true;
  const io::NumericData data = io::read_numeric_file(path, opt);
  static const char* want[] = {"time", "vx", "vy", "vz", "omega"};
  bool header_ok = data.header.size() == 5;
  for (std::size_t c = 0; header_ok && c < 5; ++c)
    header_ok = lower_trimmed(data.header[c]) == want[c];
  if (!header_ok)
    throw InputError(path + ": motion table needs the header line 'time, vx, vy, vz, omega' "
                            "(SI units: s, m/s, rad/s)");
  std::vector<MotionTableRow> rows;
  for (const io::NumericBlock& b : data.blocks)
    for (std::size_t r = 0; r < b.rows.size(); ++r) {
      const auto& v = b.rows[r];
      const std::string where = path + ":" + std::to_string(b.first_line + r);
      if (v.size() != 5)
        throw InputError(where + ": expected 5 columns, got " + std::to_string(v.size()));
      for (double x : v)
        if (!std::isfinite(x)) throw InputError(where + ": values must be finite");
      if (!rows.empty() && !(v[0] > rows.back().time))
        throw InputError(where + ": times must increase strictly (" + std::to_string(v[0]) +
                         " s after " + std::to_string(rows.back().time) + " s)");
      rows.push_back({v[0], {v[1], v[2], v[3]}, v[4]});
    }
  if (rows.empty()) throw InputError(path + ": motion table has no rows");
  return rows;
}

TableMotion::TableMotion(const std::vector<MotionTableRow>& rows, const Vec3& axis,
                         const Vec3& origin)
    : axis_(unit_axis(axis, "table motion axis")), origin_(origin) {
  std::vector<double> t, c[4];
  for (const MotionTableRow& r : rows) {
    t.push_back(r.time);
    c[0].push_back(r.velocity.x);
    c[1].push_back(r.velocity.y);
    c[2].push_back(r.velocity.z);
    c[3].push_back(r.omega);
  }
  for (int d = 0; d < 3; ++d) v_[d] = PiecewiseLinear(t, c[d]);
  omega_ = PiecewiseLinear(t, c[3]);
  set_time(0.0);
}

void TableMotion::set_time(double t) {
  const double angle = omega_.integral(t);
  pose_.rotation = angle != 0.0 ? rotation_from_axis_angle(axis_, angle) : Mat3{};
  pose_.pivot = origin_;
  pose_.position = origin_ + Vec3{v_[0].integral(t), v_[1].integral(t), v_[2].integral(t)};
  velocity_.linear = {v_[0].value(t), v_[1].value(t), v_[2].value(t)};
  velocity_.omega = axis_ * omega_.value(t);
  velocity_.centre = pose_.position;
}

void TableMotion::advance(double t, double /*dt*/, const Load& /*load*/) {
  set_time(t);
}

} // namespace pstac::mesh
