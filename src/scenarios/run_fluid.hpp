// RunFluid: a fluid stepped beside a particle scenario, provided by the coupling module.
#pragma once

#include "core/config/config.hpp"
#include "core/config/schema.hpp"
#include "io/run_directory.hpp"
#include "io/summary_json.hpp"
#include "scenarios/dem_setup.hpp"
#include "scenarios/registry.hpp"

#include <memory>

namespace pstac::scenarios {

// The coupling module (built with the CFD) provides it; the scenarios only call it, so they
// do not depend on the fluid solver. Order of use: make (after the DEM set-up, before anything
// is written), open (once the run directory exists), after_dem_step (every DEM step), close.
class RunFluid {
public:
  virtual ~RunFluid() = default;
  virtual void open(const io::RunDirectory& dir) = 0;
  virtual void after_dem_step() = 0;
  virtual void close(io::Summary& summary) = 0;
};

struct FluidPlugin {
  // Adds the fluid's sections to a scenario's schema, all optional.
  void (*add_optional_schema)(config::Schema& s) = nullptr;
  std::unique_ptr<RunFluid> (*make)(const config::Config& cfg, const RunContext& ctx,
                                    DemSetup& setup) = nullptr;
};

// Set once at start-up (before any schema is built); empty in a build without the CFD.
void set_fluid_plugin(const FluidPlugin& plugin);
const FluidPlugin& fluid_plugin();

} // namespace pstac::scenarios
