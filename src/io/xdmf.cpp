#include "io/xdmf.hpp"

#include "io/snapshot_layout.hpp"

#include <fmt/format.h>

namespace pstac::io {

namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

void data_item(std::string& out, const XdmfData& d, const char* indent) {
  std::string dims;
  for (auto n : d.dims) dims += (dims.empty() ? "" : " ") + std::to_string(n);
  fmt::format_to(std::back_inserter(out),
                 "{}<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
                 "Format=\"HDF\">{}:{}</DataItem>\n",
                 indent, dims, d.number_type, d.precision, escape(d.h5_file), escape(d.dataset));
}

void grid(std::string& out, const XdmfGrid& g) {
  auto o = std::back_inserter(out);
  fmt::format_to(o, "      <Grid Name=\"{}\" GridType=\"Uniform\">\n", escape(g.name));
  // {} gives the shortest text that reads back to the same double.
  fmt::format_to(o, "        <Time Value=\"{}\"/>\n", g.time);
  if (g.connectivity) {
    fmt::format_to(o, "        <Topology TopologyType=\"{}\" NumberOfElements=\"{}\"{}>\n",
                   g.topology, g.elements,
                   g.topology == "Polyvertex" ? " NodesPerElement=\"1\""
                   : g.topology == "Polyline" ? " NodesPerElement=\"2\""
                                              : "");
    data_item(out, *g.connectivity, "          ");
    out += "        </Topology>\n";
  } else {
    fmt::format_to(o,
                   "        <Topology TopologyType=\"{}\" NumberOfElements=\"{}\" "
                   "NodesPerElement=\"1\"/>\n",
                   g.topology, g.elements);
  }
  out += "        <Geometry GeometryType=\"XYZ\">\n";
  data_item(out, g.geometry, "          ");
  out += "        </Geometry>\n";
  for (const XdmfAttribute& a : g.attributes) {
    fmt::format_to(o, "        <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n",
                   escape(a.name), a.type);
    data_item(out, a.data, "          ");
    out += "        </Attribute>\n";
  }
  out += "      </Grid>\n";
}

XdmfData item(const std::string& file, const char* dataset, std::uint64_t rows, int cols,
              snapshot_layout::Kind kind) {
  XdmfData d;
  d.h5_file = file;
  d.dataset = std::string("/") + dataset;
  d.dims = cols == 1 ? std::vector<std::uint64_t>{rows}
                     : std::vector<std::uint64_t>{rows, static_cast<std::uint64_t>(cols)};
  d.number_type = kind == snapshot_layout::Kind::f64 ? "Float" : "Int";
  d.precision = kind == snapshot_layout::Kind::i32 ? 4 : 8;
  return d;
}

} // namespace

std::string temporal_collection_xml(const std::string& name, std::span<const XdmfGrid> grids) {
  std::string out = "<?xml version=\"1.0\" ?>\n"
                    "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
                    "  <Domain>\n";
  fmt::format_to(std::back_inserter(out),
                 "    <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
                 escape(name));
  for (const XdmfGrid& g : grids) grid(out, g);
  out += "    </Grid>\n"
         "  </Domain>\n"
         "</Xdmf>\n";
  return out;
}

XdmfGrid particle_grid(const std::string& h5_file, std::uint64_t particles, long step,
                       double time) {
  XdmfGrid g;
  g.name = "particles_" + snapshot_layout::step_digits(step);
  g.time = time;
  g.topology = "Polyvertex";
  g.elements = particles;
  g.connectivity =
      item(h5_file, snapshot_layout::kConnectivity, particles, 1, snapshot_layout::Kind::i64);
  for (const auto& d : snapshot_layout::kParticleDatasets) {
    XdmfData data = item(h5_file, d.name, particles, d.cols, d.kind);
    if (std::string_view(d.name) == snapshot_layout::kGeometry) {
      g.geometry = std::move(data);
    } else {
      g.attributes.push_back({d.name, d.cols == 3 ? "Vector" : "Scalar", std::move(data)});
    }
  }
  return g;
}

namespace {

// Vertices and cells of `corners` each, as snapshot_layout stores a mesh or a line set.
XdmfGrid cells_grid(const std::string& h5_file, std::uint64_t vertices, std::uint64_t cells,
                    long step, double time, const char* prefix, const char* topology,
                    const char* dataset, int corners) {
  using snapshot_layout::Kind;
  XdmfGrid g;
  g.name = prefix + snapshot_layout::step_digits(step);
  g.time = time;
  g.topology = topology;
  g.elements = cells;
  g.connectivity = item(h5_file, dataset, cells, corners, Kind::i32);
  g.geometry = item(h5_file, snapshot_layout::kMeshVertices, vertices, 3, Kind::f64);
  return g;
}

} // namespace

XdmfGrid mesh_grid(const std::string& h5_file, std::uint64_t vertices, std::uint64_t triangles,
                   long step, double time) {
  return cells_grid(h5_file, vertices, triangles, step, time, "mesh_", "Triangle",
                    snapshot_layout::kMeshTriangles, 3);
}

XdmfGrid lines_grid(const std::string& h5_file, std::uint64_t vertices, std::uint64_t segments,
                    long step, double time) {
  return cells_grid(h5_file, vertices, segments, step, time, "lines_", "Polyline",
                    snapshot_layout::kMeshSegments, 2);
}

} // namespace pstac::io
