#include "cfd/flow_output.hpp"

#include "cfd/field_interpolation.hpp"
#include "cfd/grid_loops.hpp"
#include "io/atomic_file.hpp"
#include "io/h5_write.hpp"
#include "parallel/gather.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace pstac::cfd {

std::vector<std::array<double, 4>> sample_points(const FlowSolver& flow,
                                                 const std::vector<Vec3>& points) {
  const FluidLayout& layout = flow.layout();
  const FluidGrid& g = layout.grid();
  std::vector<double> values(points.size() * 4, 0.0), found(points.size(), 0.0);
  for (std::size_t q = 0; q < points.size(); ++q) {
    std::array<int, 3> cell{}, pc{};
    bool inside = true;
    for (int a = 0; a < 3; ++a) {
      cell[a] = cell_along(g, a, comp(points[q], a));
      if (cell[a] < 0)
        inside = false;
      else
        pc[a] = layout.patch_along(a, cell[a]);
    }
    if (!inside) continue;
    const int k = layout.local_of(layout.patch_index(pc));
    if (k < 0) continue;
    found[q] = 1.0;
    for (int c = 0; c < g.dims(); ++c)
      values[4 * q + c] =
          interpolate(g, flow.velocity()[c][k], static_cast<Loc>(c), cell, points[q]);
    values[4 * q + 3] = interpolate(g, flow.kinematic_pressure()[k], Loc::Centre, cell, points[q]);
  }
  MPI_Allreduce(MPI_IN_PLACE, values.data(), static_cast<int>(values.size()), MPI_DOUBLE, MPI_SUM,
                layout.comm());
  MPI_Allreduce(MPI_IN_PLACE, found.data(), static_cast<int>(found.size()), MPI_DOUBLE, MPI_SUM,
                layout.comm());
  std::vector<std::array<double, 4>> out(points.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t q = 0; q < points.size(); ++q)
    for (int c = 0; c < 4; ++c) out[q][c] = found[q] > 0.0 ? values[4 * q + c] : nan;
  return out;
}

void write_probe_line(const FlowSolver& flow, const ProbeLine& line, double density,
                      const std::filesystem::path& csv) {
  std::vector<Vec3> pts;
  const int n = std::max(2, line.points);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    pts.push_back(line.start + (line.end - line.start) * s);
  }
  const auto v = sample_points(flow, pts);
  if (flow.layout().rank() != 0) return;
  std::ostringstream out;
  out << "s [m],x [m],y [m],z [m],u [m/s],v [m/s],w [m/s],p [Pa]\n";
  const double len = std::sqrt(dot(line.end - line.start, line.end - line.start));
  char buf[256];
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", len * i / (n - 1),
                  pts[i].x, pts[i].y, pts[i].z, v[i][0], v[i][1], v[i][2], density * v[i][3]);
    out << buf;
  }
  io::write_text_atomic(csv, out.str());
}

void write_fields_h5(const FlowSolver& flow, double density, const std::filesystem::path& h5,
                     const std::vector<CellField>& extra) {
  const FluidLayout& layout = flow.layout();
  const FluidGrid& g = layout.grid();
  // (linear cell index, u, v, w, p, extra...) for every owned cell.
  const std::size_t width = 5 + extra.size();
  std::vector<double> mine;
  mine.reserve(width * layout.owned_cells());
  for (std::size_t kk = 0; kk < layout.local().size(); ++kk) {
    const Patch& p = layout.local_patch(static_cast<int>(kk));
    std::array<int, 3> x{};
    for (x[2] = p.lo[2]; x[2] < p.lo[2] + p.n[2]; ++x[2])
      for (x[1] = p.lo[1]; x[1] < p.lo[1] + p.n[1]; ++x[1])
        for (x[0] = p.lo[0]; x[0] < p.lo[0] + p.n[0]; ++x[0]) {
          mine.push_back(x[0] + static_cast<double>(g.cells(0)) *
                                    (x[1] + static_cast<double>(g.cells(1)) * x[2]));
          for (int c = 0; c < 3; ++c) {
            if (c >= g.dims()) {
              mine.push_back(0.0);
              continue;
            }
            std::array<int, 3> y = x;
            y[c] += 1;
            mine.push_back(0.5 * (flow.velocity()[c][kk].at(x) + flow.velocity()[c][kk].at(y)));
          }
          mine.push_back(density * flow.kinematic_pressure()[kk].at(x));
          for (const CellField& f : extra) mine.push_back((*f.parts)[kk].at(x));
        }
  }
  const std::vector<double> all = parallel::gather_doubles(mine, layout.comm(), 0);
  if (layout.rank() != 0) return;
  const std::size_t n = static_cast<std::size_t>(g.total_cells());
  std::vector<double> vel(3 * n), pres(n);
  std::vector<std::vector<double>> more(extra.size(), std::vector<double>(n));
  for (std::size_t r = 0; r + width - 1 < all.size(); r += width) {
    const auto i = static_cast<std::size_t>(all[r]);
    for (int c = 0; c < 3; ++c) vel[3 * i + c] = all[r + 1 + c];
    pres[i] = all[r + 4];
    for (std::size_t e = 0; e < extra.size(); ++e) more[e][i] = all[r + 5 + e];
  }
  io::H5Handle file = io::h5::create_file(h5, MPI_COMM_NULL);
  {
    io::H5Handle d = io::h5::create_dataset(file.get(), "/velocity", H5T_IEEE_F64LE, n, 3);
    io::h5::write_rows(d.get(), H5T_NATIVE_DOUBLE, vel.data(), 0, n, 3, false);
    io::H5Handle q = io::h5::create_dataset(file.get(), "/pressure", H5T_IEEE_F64LE, n, 1);
    io::h5::write_rows(q.get(), H5T_NATIVE_DOUBLE, pres.data(), 0, n, 1, false);
    for (std::size_t e = 0; e < extra.size(); ++e) {
      io::H5Handle m =
          io::h5::create_dataset(file.get(), "/" + extra[e].name, H5T_IEEE_F64LE, n, 1);
      io::h5::write_rows(m.get(), H5T_NATIVE_DOUBLE, more[e].data(), 0, n, 1, false);
    }
    static const char* names[3] = {"/x", "/y", "/z"};
    for (int a = 0; a < 3; ++a) {
      std::vector<double> f(g.cells(a) + 1);
      for (int i = 0; i <= g.cells(a); ++i) f[i] = g.face(a, i);
      io::H5Handle c = io::h5::create_dataset(file.get(), names[a], H5T_IEEE_F64LE, f.size(), 1);
      io::h5::write_rows(c.get(), H5T_NATIVE_DOUBLE, f.data(), 0, f.size(), 1, false);
    }
  }
  io::h5::close_file(file, h5);
}

std::string fields_xdmf(const FluidGrid& g, const std::vector<std::string>& h5_names,
                        const std::vector<double>& times, const std::vector<std::string>& extra) {
  std::ostringstream x;
  const long nx = g.cells(0), ny = g.cells(1), nz = g.cells(2);
  const long n = nx * ny * nz;
  x << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
    << "  <Grid Name=\"fluid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t s = 0; s < h5_names.size(); ++s) {
    const std::string& f = h5_names[s];
    x << "   <Grid Name=\"fluid_" << s << "\" GridType=\"Uniform\">\n"
      << "    <Time Value=\"" << times[s] << "\"/>\n"
      << "    <Topology TopologyType=\"3DRectMesh\" Dimensions=\"" << nz + 1 << " " << ny + 1 << " "
      << nx + 1 << "\"/>\n"
      << "    <Geometry GeometryType=\"VXVYVZ\">\n";
    const char* axes[3] = {"x", "y", "z"};
    const long dims[3] = {nx + 1, ny + 1, nz + 1};
    for (int a = 0; a < 3; ++a)
      x << "     <DataItem Dimensions=\"" << dims[a]
        << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << f << ":/" << axes[a]
        << "</DataItem>\n";
    x << "    </Geometry>\n"
      << "    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Cell\">\n"
      << "     <DataItem Dimensions=\"" << n
      << " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << f
      << ":/velocity</DataItem>\n    </Attribute>\n"
      << "    <Attribute Name=\"pressure\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
      << "     <DataItem Dimensions=\"" << n
      << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << f
      << ":/pressure</DataItem>\n    </Attribute>\n";
    for (const std::string& e : extra)
      x << "    <Attribute Name=\"" << e << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        << "     <DataItem Dimensions=\"" << n
        << "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">" << f << ":/" << e
        << "</DataItem>\n    </Attribute>\n";
    x << "   </Grid>\n";
  }
  x << "  </Grid>\n </Domain>\n</Xdmf>\n";
  return x.str();
}

void FieldSeries::write() {
  char name[64];
  std::snprintf(name, sizeof name, "fluid_%06zu.h5", names.size());
  write_fields_h5(flow, density, dir.snapshots_dir() / name, extra);
  names.push_back(std::string("snapshots/") + name);
  times.push_back(flow.time());
  std::vector<std::string> extra_names;
  for (const CellField& f : extra) extra_names.push_back(f.name);
  if (dir.is_root())
    io::write_text_atomic(dir.root() / "fluid.xdmf",
                          fields_xdmf(flow.layout().grid(), names, times, extra_names));
}

} // namespace pstac::cfd
