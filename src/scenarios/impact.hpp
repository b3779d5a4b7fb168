// Scenario "impact": one sphere hits a plane or a second sphere (Chung & Ooi quantities).
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::scenarios {

const config::Schema& impact_schema();
int impact_run(const config::Config& cfg, const RunContext& ctx);

// The outputs studies read (normal_restitution, tangential_restitution, ...; see impact.cpp).
const std::vector<OutputSpec>& impact_outputs();
// One impact, computed on every rank (it is serial and deterministic); writes nothing.
Outputs impact_measure(const config::Config& cfg, const RunContext& ctx);

} // namespace pstac::scenarios
