// Study "predict": a saved surrogate evaluated at new inputs or over a process-map grid, with
// the operator query (limits, the best point within them) and proposed next design points.
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::studies {

const config::Schema& predict_schema();
int predict_run(const config::Config& cfg, const scenarios::RunContext& ctx);

} // namespace pstac::studies
