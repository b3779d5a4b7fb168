// Scenario "drilling": a drag bit under a constant weight on bit drills a bonded core.
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::scenarios {

const config::Schema& drilling_schema();
int drilling_run(const config::Config& cfg, const RunContext& ctx);
// The outputs studies can measure (RoP, time to depth, torque, MSE, cuttings).
const std::vector<OutputSpec>& drilling_outputs();
Outputs drilling_measure(const config::Config& cfg, const RunContext& ctx);

} // namespace pstac::scenarios
