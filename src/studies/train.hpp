// Study "train": a surrogate (network or Gaussian process) fitted to a results table, with
// held-out testing and optional k-fold cross-validation, the network trained data-parallel over
// the ranks.
#pragma once

#include "scenarios/registry.hpp"

namespace pstac::studies {

const config::Schema& train_schema();
int train_run(const config::Config& cfg, const scenarios::RunContext& ctx);

} // namespace pstac::studies
