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

class RunState;

struct DemRunResult {
  double wall_seconds = 0.0;
  long steps = 0;
  double particle_steps_per_second = 0.0;
  bool stopped_early = false; // `stop_when` ended the run before its duration
};

// Creates the run directory, writes config.ini and provenance.json, runs the solver to the
// configured duration with progress lines, timeseries.csv and snapshots (first, every
// snapshot_interval, last), and fills the common part of `summary` (not yet written).
// `after_step`, if given, is called on every rank after every step (a probe that needs each
// step, such as the rheometer's energy integral; it must not call collectives unless every
// rank does). `stop_when`, if given, is called on every rank at every timeseries sample and
// ends the run there when it returns true; it may call collectives and must answer the same
// on every rank (e.g. a pile that has come to rest). A solver that already ran continues
// from its time for setup.duration more.
DemRunResult run_dem(const config::Config& cfg, const RunContext& ctx, DemSetup& setup,
                     const io::RunDirectory& dir, io::Summary& summary,
                     const std::function<void()>& after_step = {},
                     const std::function<bool(const RunState&)>& stop_when = {});

} // namespace pstac::scenarios
