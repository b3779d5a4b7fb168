// A triangle surface with per-triangle fields as a legacy VTK file (ParaView opens it as is).
#pragma once

#include "core/vec3.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pstac::io {

// Writes `path` atomically: POLYDATA with the vertices, the triangles and, per triangle, each
// named field (one value per triangle). Throws RunError when it cannot be written.
void write_vtk_surface(const std::filesystem::path& path, const std::string& title,
                       const std::vector<Vec3>& vertices,
                       const std::vector<std::array<int, 3>>& triangles,
                       const std::vector<std::pair<std::string, std::vector<double>>>& fields);

} // namespace pstac::io
