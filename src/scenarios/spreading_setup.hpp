// Scenario "spreading" set-up: the [spreading] keys, substrate and spreader bodies, input checks.
#pragma once

#include "core/config/config.hpp"
#include "core/config/schema.hpp"
#include "dem/layer_metrics.hpp"
#include "mesh/mesh_body.hpp"
#include "scenarios/dem_setup.hpp"

#include <mpi.h>
#include <vector>

namespace pstac::scenarios {

// Adds [spreading] to a schema that already has the DEM sections.
void add_spreading_schema(config::Schema& schema);

struct SpreadingSetup {
  DemSetup dem;
  mesh::MeshBody* spreader = nullptr; // owned by the solver
  mesh::MeshBody* substrate = nullptr;
  dem::ProfileGrid grid;    // the sampling region's profilometer points
  std::vector<double> base; // substrate height at each of them (b, read before the pass)
  double sq_target = 0.0;   // [spreading] sq (generated substrates)
  double sq_measured = 0.0; // RMS of the substrate's heights about their mean
  double speed = 0.0;       // U (m/s)
  double omega = 0.0;       // thesis sign: > 0 anticlockwise seen with the travel to the right
  double start_time = 0.0;  // the pass starts
  double pass_end = 0.0;    // and ends
  double x_start = 0.0, x_end = 0.0; // spreader axis (roller) or mid-thickness (blade)
  double half_width = 0.0;           // of the spreader along x
  double surface_z = 0.0;            // mean substrate height: the gap is measured from it
};

// Builds the solver with the substrate and the spreader on its pass programme, and checks the
// set-up before any step: a spreader that starts inside the supply, a gap smaller than the
// smallest particle, a substrate with holes under the pass, a sampling region off the
// substrate or not swept by the spreader. Throws InputError naming the file and key.
SpreadingSetup build_spreading(const config::Config& cfg, MPI_Comm comm);

} // namespace pstac::scenarios
