// Scenario "spreading": a roller or blade spreads a powder layer; the layer's metrics are measured.
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::scenarios {

const config::Schema& spreading_schema();
int spreading_run(const config::Config& cfg, const RunContext& ctx);
// --check: builds the run's set-up (substrate, spreader, supply checks), writes nothing.
int spreading_check(const config::Config& cfg, const RunContext& ctx);
// The outputs studies can measure (layer metrics), and a run that returns them on every rank.
const std::vector<OutputSpec>& spreading_outputs();
Outputs spreading_measure(const config::Config& cfg, const RunContext& ctx);

} // namespace pstac::scenarios
