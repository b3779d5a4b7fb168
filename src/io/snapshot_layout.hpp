// The datasets of a particle snapshot file, shared by the writer, the XDMF index and readers.
#pragma once

#include <array>
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace pstac::io::snapshot_layout {

enum class Kind { f64, i64, i32 };

struct Dataset {
  const char* name; // "/name" in the file; also the XDMF attribute name
  int cols;         // 3 for vectors, 1 for scalars
  Kind kind;
};

inline constexpr const char* kGeometry = "position";
inline constexpr std::array<Dataset, 8> kParticleDatasets{{
    {"position", 3, Kind::f64},
    {"velocity", 3, Kind::f64},
    {"angular_velocity", 3, Kind::f64},
    {"force", 3, Kind::f64},
    {"radius", 1, Kind::f64},
    {"mass", 1, Kind::f64},
    {"id", 1, Kind::i64},
    {"material", 1, Kind::i32},
}};

// Point cells 0..N-1 (int64) for the Polyvertex topology: ParaView's Xdmf3 readers make no
// cells without them, and a dataset with no cells shows nothing in the default views.
inline constexpr const char* kConnectivity = "connectivity";

inline constexpr const char* kMeshVertices = "vertices";   // M × 3 float64
inline constexpr const char* kMeshTriangles = "triangles"; // K × 3 int32, 0-based
inline constexpr const char* kMeshSegments = "segments";   // K × 2 int32, 0-based (line sets)

// Root-group attributes of every snapshot file.
inline constexpr const char* kTimeAttribute = "time"; // float64, s
inline constexpr const char* kStepAttribute = "step"; // int64

inline std::string step_digits(long step) {
  char text[32];
  std::snprintf(text, sizeof text, "%06ld", step);
  return text;
}
inline std::string particle_file_name(long step) {
  return "particles_" + step_digits(step) + ".h5";
}
inline std::string mesh_file_name(std::string_view mesh, long step) {
  return "mesh_" + std::string(mesh) + "_" + step_digits(step) + ".h5";
}

} // namespace pstac::io::snapshot_layout
