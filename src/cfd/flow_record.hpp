// FlowRecord: the cfd scenario's time series (solver figures, body loads, probe points).
#pragma once

#include "cfd/flow_case.hpp"
#include "io/run_directory.hpp"
#include "io/timeseries_csv.hpp"

#include <memory>
#include <vector>

namespace pstac::cfd {

// Columns: step, time, dt, pressure iterations and residual, max |du|/dt, max |div u|, kinetic
// energy, then per body its force, torque about z and (with [cfd] reference_speed and
// reference_length) the force coefficients c = 2 F / (rho U^2 A), A = D L_z in 2D or
// pi D^2 / 4 in 3D, then per probe point p, u, v, w. Rows are collective (the probes are);
// rank 0 writes them.
class FlowRecord {
public:
  FlowRecord(const FlowCase& fc, const FlowSolver& flow, const io::RunDirectory& dir);
  void append(const StepStats& st, double dt);
  void close();
  // The last row's body and probe columns by name, for the summary.
  std::vector<std::pair<std::string, double>> last_observations() const;

private:
  const FlowCase& fc_;
  const FlowSolver& flow_;
  std::vector<io::Column> columns_;
  std::vector<Vec3> points_;
  double coef_scale_ = 0.0;
  std::unique_ptr<io::TimeSeriesWriter> writer_;
  std::vector<double> last_;
};

} // namespace pstac::cfd
