// FlowCase: a fluid-only run read from a config ([grid], [fluid], [boundary], [cfd], [line.*]).
#pragma once

#include "cfd/boundary.hpp"
#include "cfd/flow_output.hpp"
#include "cfd/flow_solver.hpp"
#include "core/config/config.hpp"
#include "core/config/schema.hpp"
#include "mesh/motion.hpp"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace pstac::cfd {

// An immersed rigid body [body.NAME] (see immersed_body.hpp).
struct BodySpec {
  std::string name;
  std::string shape; // cylinder (along z), sphere or mesh
  std::string mesh;  // mesh: the STL file
  Vec3 centre;
  std::shared_ptr<mesh::Motion> motion; // [body.NAME] motion (pstac's mesh motions)
  double radius = 0.0;
  double spacing = 1.0;    // marker spacing in cell widths
  double retraction = 0.3; // markers this many cell widths inside the surface
};

// A probe point [point.NAME]: its pressure and velocity go to the time series.
struct ProbePoint {
  std::string name;
  Vec3 at;
};

struct FlowCase {
  std::array<AxisSpec, 3> axes;
  int dims = 2;
  std::array<bool, 3> periodic{false, false, false};
  int patch_cells = 8;
  double density = 1000.0;
  Boundaries bc;
  FlowSettings settings;
  double end_time = 1.0;
  double fixed_dt = 0.0;          // 0: the stable step, recomputed every step
  double steady_tolerance = 0.0;  // stop when max |du| / dt falls below it (0: never)
  long max_steps = 0;             // 0: no limit
  double field_interval = 0.0;    // 0: fields at the end only
  double progress_interval = 5.0; // wall seconds
  std::vector<ProbeLine> lines;
  std::vector<BodySpec> bodies;
  std::vector<ProbePoint> points;
  double reference_speed = 0.0;  // force coefficients' U (0: none)
  double reference_length = 0.0; // and their length (diameter); per unit z-length in 2D
};

// The bodies' markers on this grid: spacing in units of the cell width at the body's centre.
std::vector<ImmersedBody> make_bodies(const FlowCase& fc, const FluidGrid& grid);

// Adds the fluid sections to a scenario's schema.
void add_flow_schema(config::Schema& schema);

// Reads and checks the fluid sections; InputError names the file, section and key.
FlowCase read_flow_case(const config::Config& cfg);
// The same, its InputError made collective (every rank reads the same config and throws the
// same error: printed once).
FlowCase read_flow_case_collectively(const config::Config& cfg);

} // namespace pstac::cfd
