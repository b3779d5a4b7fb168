// Scenario "drilling" set-up: the [drilling] keys, the core from a sample file held in a
// sleeve on a floor, and the drag bit pressed down by a constant weight on bit and turning.
#pragma once

#include "core/config/config.hpp"
#include "core/config/schema.hpp"
#include "mesh/mesh_body.hpp"
#include "mesh/motion_force.hpp"
#include "scenarios/dem_setup.hpp"

#include <mpi.h>
#include <string>

namespace pstac::scenarios {

// Adds [drilling] to a schema that already has the DEM sections.
void add_drilling_schema(config::Schema& schema);

struct DrillingSetup {
  DemSetup dem;
  mesh::MeshBody* bit = nullptr; // owned by the solver
  const mesh::ForceMotion* bit_motion = nullptr;
  double wob = 0.0;          // N, pressing the bit down
  double omega = 0.0;        // rad/s about +z
  double bit_radius = 0.0;   // of the face
  double rock_top = 0.0;     // the core's top face at the start (bonded grains), z
  double target_depth = 0.0; // the run ends when the bit has drilled this deep
  long loose_at_start = 0;   // grains without a bond when drilling starts
  double film_damping = 0.0; // N s/m of the lubricating film (fluid = film), else 0
  bool move_worn = false;    // [drilling] move_worn_vertices: the bit's surface recedes
};

// Builds the solver, loads [drilling] sample (a point_load sample.h5 of the same fill), and
// adds the sleeve and floor around and under the core and the bit above it. Throws InputError
// naming the file and key: a WoB that does not press the bit onto the rock, a bit that starts
// inside the rock, a sample of another mould, gravity.
DrillingSetup build_drilling(const config::Config& cfg, MPI_Comm comm);

// Collective: the grains (over every rank) that have no intact bond.
long loose_grains(const dem::Solver& solver, const dem::BondSet& bonds);

} // namespace pstac::scenarios
