// The time loop every particle scenario shares: insertion, stepping, time series, snapshots.
#pragma once

#include "core/config/config.hpp"
#include "io/run_directory.hpp"
#include "io/summary_json.hpp"
#include "scenarios/dem_setup.hpp"
#include "scenarios/registry.hpp"

#include <functional>
#include <string>

namespace pstac::scenarios {

struct DemRunResult {
  double wall_seconds = 0.0;
  long steps = 0;
  double particle_steps_per_second = 0.0;
};

// Creates the run directory, writes config.ini and provenance.json, runs the solver to the
// configured duration with progress lines, timeseries.csv and snapshots (first, every
// snapshot_interval, last), and fills the common part of `summary` (not yet written).
// `after_step`, if given, is called on every rank after every step (a probe that needs each
// step, such as the rheometer's energy integral; it must not call collectives unless every
// rank does). A solver that already ran continues from its time for setup.duration more.
DemRunResult run_dem(const config::Config& cfg, const RunContext& ctx, DemSetup& setup,
                     const io::RunDirectory& dir, io::Summary& summary,
                     const std::function<void()>& after_step = {});

} // namespace pstac::scenarios
