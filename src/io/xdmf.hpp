// XDMF (2 and 3) index text: a temporal collection of grids whose arrays live in HDF5 files.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace pstac::io {

struct XdmfData {
  std::string h5_file;               // relative to the .xdmf file
  std::string dataset;               // "/position"
  std::vector<std::uint64_t> dims;   // {N, 3} or {N}
  std::string number_type = "Float"; // "Float" or "Int"
  int precision = 8;                 // bytes
};

struct XdmfAttribute {
  std::string name;
  std::string type; // "Scalar" or "Vector"
  XdmfData data;
};

struct XdmfGrid {
  std::string name;
  double time = 0.0;
  std::string topology;                 // "Polyvertex", "Triangle" or "Polyline" (segments)
  std::uint64_t elements = 0;           // points for Polyvertex, triangles for Triangle
  std::optional<XdmfData> connectivity; // point indices per element (K × 3 for Triangle)
  XdmfData geometry;                    // XYZ
  std::vector<XdmfAttribute> attributes;
};

// The whole .xdmf document: one Domain holding a Temporal Collection named `name`.
std::string temporal_collection_xml(const std::string& name, std::span<const XdmfGrid> grids);

// Grids describing the files that SnapshotWriter writes (see snapshot_layout.hpp).
XdmfGrid particle_grid(const std::string& h5_file, std::uint64_t particles, long step, double time);
XdmfGrid mesh_grid(const std::string& h5_file, std::uint64_t vertices, std::uint64_t triangles,
                   long step, double time);
// A set of line segments (e.g. the bonds between particles) in the same layout.
XdmfGrid lines_grid(const std::string& h5_file, std::uint64_t vertices, std::uint64_t segments,
                    long step, double time);

} // namespace pstac::io
