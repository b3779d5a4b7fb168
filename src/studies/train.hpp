// Studies "train" (a surrogate network fitted to a results table, with held-out testing and
// optional k-fold cross-validation, trained data-parallel over the ranks) and "predict" (a
// saved surrogate evaluated at new inputs).
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::studies {

const config::Schema& train_schema();
int train_run(const config::Config& cfg, const scenarios::RunContext& ctx);

const config::Schema& predict_schema();
int predict_run(const config::Config& cfg, const scenarios::RunContext& ctx);

} // namespace pstac::studies
