// Flow output: cell-centred fields as HDF5 + XDMF (ParaView), and line probes as CSV.
#pragma once

#include "cfd/flow_solver.hpp"
#include "io/run_directory.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace pstac::cfd {

// The velocity (u, v, w) and the kinematic pressure at point x, interpolated linearly from
// the staggered values; computed by the rank owning the cell there and shared with all ranks
// (collective). Points outside the domain give NaN.
std::vector<std::array<double, 4>> sample_points(const FlowSolver& flow,
                                                 const std::vector<Vec3>& points);

// One straight line of `points` samples from `start` to `end`, written as CSV
// (s, x, y, z, u, v, w, p) with the pressure times `density`. Collective; rank 0 writes.
struct ProbeLine {
  std::string name;
  Vec3 start, end;
  int points = 101;
};
void write_probe_line(const FlowSolver& flow, const ProbeLine& line, double density,
                      const std::filesystem::path& csv);

// A further cell-centred scalar written beside the flow's fields (e.g. the coupling's solid
// fraction): one array per local patch, made by layout.make_array(k, Loc::Centre).
struct CellField {
  std::string name;
  const std::vector<PatchArray>* parts = nullptr;
};

// Cell-centred velocity and pressure gathered onto rank 0 and written to `h5` (datasets
// /velocity N x 3, /pressure N, /x /y /z face coordinates, and /NAME N for each of `extra`);
// collective.
void write_fields_h5(const FlowSolver& flow, double density, const std::filesystem::path& h5,
                     const std::vector<CellField>& extra = {});

// The XDMF index (3DRectMesh, cell-centred attributes) of fields files written at `times`;
// `h5_names` relative to the .xdmf file; `extra`: the further scalars' names.
std::string fields_xdmf(const FluidGrid& grid, const std::vector<std::string>& h5_names,
                        const std::vector<double>& times,
                        const std::vector<std::string>& extra = {});

// The field snapshots of a run: snapshots/fluid_NNNNNN.h5 and fluid.xdmf (rewritten by rank 0
// after each) listing them with their times. write() is collective.
struct FieldSeries {
  const FlowSolver& flow;
  const io::RunDirectory& dir;
  double density;
  std::vector<std::string> names;
  std::vector<double> times;
  std::vector<CellField> extra;
  void write();
};

} // namespace pstac::cfd
