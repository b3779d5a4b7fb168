// Study "synthesize": measured-format data made by running a scenario at planned conditions
// with a hidden model and Gaussian noise; the truth goes to a separate file (for the tests
// that hide an effect from the diagnosis, and for trying a design before measuring).
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::studies {

const config::Schema& synthesize_schema();
int synthesize_run(const config::Config& cfg, const scenarios::RunContext& ctx);

} // namespace pstac::studies
