#include "io/vtk_surface.hpp"

#include "io/atomic_file.hpp"

#include <sstream>

namespace pstac::io {

void write_vtk_surface(const std::filesystem::path& path, const std::string& title,
                       const std::vector<Vec3>& vertices,
                       const std::vector<std::array<int, 3>>& triangles,
                       const std::vector<std::pair<std::string, std::vector<double>>>& fields) {
  std::ostringstream o;
  o.precision(12);
  o << "# vtk DataFile Version 3.0\n" << title << "\nASCII\nDATASET POLYDATA\n";
  o << "POINTS " << vertices.size() << " double\n";
  for (const Vec3& v : vertices) o << v.x << ' ' << v.y << ' ' << v.z << '\n';
  o << "POLYGONS " << triangles.size() << ' ' << 4 * triangles.size() << '\n';
  for (const auto& t : triangles) o << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  if (!fields.empty()) o << "CELL_DATA " << triangles.size() << '\n';
  for (const auto& [name, values] : fields) {
    o << "SCALARS " << name << " double 1\nLOOKUP_TABLE default\n";
    for (double v : values) o << v << '\n';
  }
  write_text_atomic(path, o.str());
}

} // namespace pstac::io
