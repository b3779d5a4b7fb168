// Study "farm": a design of simulations over a base config ([design], [factor.NAME]) run by
// groups of ranks, resumable, into one results table (results.csv).
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::studies {

const config::Schema& farm_schema();
int farm_run(const config::Config& cfg, const scenarios::RunContext& ctx);
// --check: validates the base config and every design point, lists the runs, writes nothing.
int farm_check(const config::Config& cfg, const scenarios::RunContext& ctx);

} // namespace pstac::studies
