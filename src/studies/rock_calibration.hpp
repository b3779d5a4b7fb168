// Study "calibrate_rock": the bond strength of a bonded rock avatar for a target point load.
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::studies {

const config::Schema& rock_calibration_schema();
int rock_calibration_run(const config::Config& cfg, const scenarios::RunContext& ctx);

} // namespace pstac::studies
