// Study "diagnose": what the avatar gets wrong against measured data, which catalogue
// extension explains it, fitted and judged on held-out measurements (docs/diagnosis.md).
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::studies {

const config::Schema& diagnosis_schema();
int diagnosis_run(const config::Config& cfg, const scenarios::RunContext& ctx);

} // namespace pstac::studies
