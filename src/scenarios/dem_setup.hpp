// Shared DEM set-up of every particle scenario: schema sections and Solver construction.
#pragma once

#include "core/config/config.hpp"
#include "core/config/schema.hpp"
#include "dem/solver.hpp"
#include "scenarios/bond_setup.hpp"

#include <memory>
#include <mpi.h>
#include <string>

namespace pstac::scenarios {

// Adds [simulation], [domain], [material.*], [contact.*.*], [wall.*], [insert.*], [bonds]
// and [output] to a schema.
void add_dem_schema(config::Schema& schema);
// For scenarios whose phases set the run length: [simulation] duration becomes optional
// (default 0) with the scenario's own `help`.
void make_duration_optional(config::Schema& schema, const std::string& help);

struct DemSetup {
  std::unique_ptr<dem::Solver> solver;
  double collision_time = 0.0; // of the stiffest, lightest pair (s)
  double duration = 0.0;       // simulated time to run (s)
  std::string backend = "cpu"; // [simulation] backend: auto, cpu or cuda
  BondSchedule bonds;          // [bonds]: the bond set and when to bond
};

// Builds the solver from a validated config; the time step is the collision time of the
// stiffest, lightest pair times [simulation] timestep_fraction unless timestep is given.
// `body_materials` names the materials of bodies a scenario adds itself (the rheometer's
// vessel and blade), so that their pairs with the particles count for the time step too.
// A run without [insert.NAME] is refused unless `particles_optional` (a coupled run whose
// fluid moves meshes alone).
DemSetup build_dem(const config::Config& cfg, MPI_Comm comm,
                   const std::vector<std::string>& body_materials = {},
                   bool particles_optional = false);

} // namespace pstac::scenarios
