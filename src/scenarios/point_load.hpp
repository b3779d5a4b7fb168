// Scenario "point_load": the ASTM D5731 point-load test of a bonded core made in a mould.
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::scenarios {

const config::Schema& point_load_schema();
int point_load_run(const config::Config& cfg, const RunContext& ctx);
// --check: builds the mould, the platens and the timetable, writes nothing.
int point_load_check(const config::Config& cfg, const RunContext& ctx);
// The outputs studies can measure (failure load, I_s, sigma_c), and a run that returns them.
const std::vector<OutputSpec>& point_load_outputs();
Outputs point_load_measure(const config::Config& cfg, const RunContext& ctx);

} // namespace pstac::scenarios
