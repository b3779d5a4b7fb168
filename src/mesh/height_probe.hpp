// Vertical ray casts onto a mesh: the surface height a profilometer reads at each sample point.
#pragma once

#include "dem/layer_metrics.hpp"
#include "mesh/tri_mesh.hpp"

#include <vector>

namespace pstac::mesh {

// The highest point of the mesh above each sample point of the grid (index j * nx + i), NaN
// where no triangle lies above or below the point (a hole, or off the mesh). Triangles seen
// edge-on (vertical walls) are skipped.
std::vector<double> surface_heights(const TriMesh& mesh, const dem::ProfileGrid& grid);

} // namespace pstac::mesh
