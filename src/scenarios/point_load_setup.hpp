// Scenario "point_load" set-up: the [point_load] keys, the mould that makes the sample, the two
// ASTM D5731 platens and the timetable of the test's phases.
#pragma once

#include "core/config/config.hpp"
#include "core/config/schema.hpp"
#include "io/sample_file.hpp"
#include "mesh/mesh_body.hpp"
#include "mesh/motion_program.hpp"
#include "mesh/motion_servo.hpp"
#include "scenarios/dem_setup.hpp"

#include <mpi.h>
#include <string>

namespace pstac::scenarios {

// Adds [point_load] to a schema that already has the DEM sections.
void add_point_load_schema(config::Schema& schema);

// The phases of one test, as times (s): fill and compaction by the piston to the core's
// height, hold, bonding, release (piston and floor back off), the mould retired, relaxation;
// then the platens close in (`approach`, planned once the free sample's extent is known) and
// the moving platen loads at `loading_rate` until failure or `max_displacement`.
struct PointLoadTimes {
  double compaction_end = 0.0, bond = 0.0, release_end = 0.0, load_start = 0.0;
};

struct PointLoadSetup {
  DemSetup dem;
  mesh::MeshBody *tube = nullptr, *floor = nullptr, *piston = nullptr; // the mould
  mesh::MeshBody *moving = nullptr, *fixed = nullptr;                  // the platens
  mesh::ProgramMotion *moving_motion = nullptr, *fixed_motion = nullptr;
  mesh::ServoMotion* servo = nullptr; // the piston's, with [point_load] confining_pressure > 0
  io::SampleGeometry core;            // the mould's core (radius, base, axis, height)
  std::string sample;      // [point_load] sample: a prepared sample to test ("" = make one)
  std::string loading;     // axial or diametral
  Vec3 axis;               // loading direction, from the moving platen towards the fixed one
  Vec3 centre;             // middle of the core
  double moving_tip = 0.0; // platen tips at the start: centre - axis * moving_tip ...
  double fixed_tip = 0.0;  // ... and centre + axis * fixed_tip
  double clearance = 0.0;  // platen to sample after the approach
  double approach_speed = 0.0, loading_rate = 0.0, max_displacement = 0.0;
  double load_drop = 0.5, confirm_displacement = 0.0, k_factor = 25.0;
  PointLoadTimes times;
};

// Builds the solver, the mould (tube, floor, piston on their programmes; unless a sample file
// is given) and the platens, and checks the set-up: one [insert.NAME] random fill of a cylinder
// region inside the domain, [bonds] enabled, no gravity, a core height the fill can be
// compacted to, platens clear of the fill. Throws InputError naming the file and key.
PointLoadSetup build_point_load(const config::Config& cfg, MPI_Comm comm);

// Once the free sample's extent along the loading axis is known (after relaxation, from
// t = times.load_start): appends the platens' approach to `clearance` from it and the moving
// platen's loading. Returns the time loading starts. Collective (the extent is a reduction).
double plan_loading(PointLoadSetup& s, const dem::Solver& solver);

} // namespace pstac::scenarios
