// Study "calibrate": mu_pp from VE1, mu_pv from VE2, V_max from the virtual rheometer.
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::studies {

const config::Schema& calibration_schema();
int calibration_run(const config::Config& cfg, const scenarios::RunContext& ctx);

} // namespace pstac::studies
