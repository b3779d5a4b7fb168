// Study "fill_height": rheometer runs at several fills; dE/dh line fits and N-RMS errors.
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::studies {

const config::Schema& fill_height_schema();
int fill_height_run(const config::Config& cfg, const scenarios::RunContext& ctx);

} // namespace pstac::studies
