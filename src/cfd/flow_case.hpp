// FlowCase: a fluid-only run read from a config ([grid], [fluid], [boundary], [cfd], [line.*]).
#pragma once

#include "cfd/boundary.hpp"
#include "cfd/flow_output.hpp"
#include "cfd/flow_solver.hpp"
#include "core/config/config.hpp"
#include "core/config/schema.hpp"

#include <array>
#include <string>
#include <vector>

namespace pstac::cfd {

struct FlowCase {
  std::array<AxisSpec, 3> axes;
  int dims = 2;
  std::array<bool, 3> periodic{false, false, false};
  int patch_cells = 8;
  double density = 1000.0;
  Boundaries bc;
  FlowSettings settings;
  double end_time = 1.0;
  double fixed_dt = 0.0;          // 0: the stable step, recomputed every step
  double steady_tolerance = 0.0;  // stop when max |du| / dt falls below it (0: never)
  long max_steps = 0;             // 0: no limit
  double field_interval = 0.0;    // 0: fields at the end only
  double progress_interval = 5.0; // wall seconds
  std::vector<ProbeLine> lines;
};

// Adds the fluid sections to a scenario's schema.
void add_flow_schema(config::Schema& schema);

// Reads and checks the fluid sections; InputError names the file, section and key.
FlowCase read_flow_case(const config::Config& cfg);

} // namespace pstac::cfd
