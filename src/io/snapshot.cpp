#include "io/snapshot.hpp"

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/collective_error.hpp"
#include "io/h5_write.hpp"
#include "io/particle_columns.hpp"
#include "io/snapshot_layout.hpp"
#include "io/xdmf.hpp"

#include <algorithm>
#include <cctype>
#include <fmt/format.h>
#include <stdexcept>

namespace pstac::io {

namespace fs = std::filesystem;
namespace layout = snapshot_layout;

namespace {

template <class T> hid_t mem_type();
template <> hid_t mem_type<double>() {
  return H5T_NATIVE_DOUBLE;
}
template <> hid_t mem_type<std::int64_t>() {
  return H5T_NATIVE_INT64;
}
template <> hid_t mem_type<std::int32_t>() {
  return H5T_NATIVE_INT32;
}
template <class T> hid_t file_type();
template <> hid_t file_type<double>() {
  return H5T_IEEE_F64LE;
}
template <> hid_t file_type<std::int64_t>() {
  return H5T_STD_I64LE;
}
template <> hid_t file_type<std::int32_t>() {
  return H5T_STD_I32LE;
}

// The Polyvertex cells of rows [first, first + count): point i is cell i.
ParticleColumn connectivity(std::uint64_t first, std::uint64_t count) {
  std::vector<std::int64_t> cells(count);
  for (std::uint64_t i = 0; i < count; ++i) cells[i] = static_cast<std::int64_t>(first + i);
  return {layout::kConnectivity, 1, std::move(cells)};
}

struct Slab {
  std::uint64_t offset, count, total; // this writer's rows [offset, offset + count) of total
};

// Writes one particle file. comm == MPI_COMM_NULL: one process writes everything.
void write_particle_file(const fs::path& path, const std::vector<ParticleColumn>& columns,
                         Slab slab, long step, double time, MPI_Comm comm) {
  H5Handle file = h5::create_file(path, comm);
  for (const ParticleColumn& column : columns) {
    std::visit(
        [&](const auto& values) {
          using T = typename std::decay_t<decltype(values)>::value_type;
          H5Handle d = h5::create_dataset(file.get(), std::string("/") + column.name,
                                          file_type<T>(), slab.total, column.cols);
          h5::write_rows(d.get(), mem_type<T>(), values.data(), slab.offset, slab.count,
                         column.cols, comm != MPI_COMM_NULL);
        },
        column.values);
  }
  h5::write_attribute(file.get(), layout::kTimeAttribute, time);
  h5::write_attribute(file.get(), layout::kStepAttribute, static_cast<std::int64_t>(step));
  h5::close_file(file, path);
}

// Vertices and cells of K corners (triangles or segments) under `cells_name`.
template <std::size_t K>
void write_cells_file(const fs::path& path, const std::vector<Vec3>& vertices,
                      const std::vector<std::array<int, K>>& cells, const char* cells_name,
                      long step, double time) {
  std::vector<double> xyz;
  xyz.reserve(3 * vertices.size());
  for (const Vec3& v : vertices) xyz.insert(xyz.end(), {v.x, v.y, v.z});
  std::vector<std::int32_t> corners;
  corners.reserve(K * cells.size());
  for (const auto& t : cells) {
    for (int c : t) {
      if (c < 0 || static_cast<std::size_t>(c) >= vertices.size()) {
        throw RunError(fmt::format("mesh {}: cell corner {} is not one of its {} vertices",
                                   path.string(), c, vertices.size()));
      }
      corners.push_back(c);
    }
  }
  H5Handle file = h5::create_file(path, MPI_COMM_NULL);
  H5Handle v = h5::create_dataset(file.get(), std::string("/") + layout::kMeshVertices,
                                  H5T_IEEE_F64LE, vertices.size(), 3);
  h5::write_rows(v.get(), H5T_NATIVE_DOUBLE, xyz.data(), 0, vertices.size(), 3, false);
  H5Handle t =
      h5::create_dataset(file.get(), std::string("/") + cells_name, H5T_STD_I32LE, cells.size(), K);
  h5::write_rows(t.get(), H5T_NATIVE_INT32, corners.data(), 0, cells.size(), K, false);
  v.close();
  t.close();
  h5::write_attribute(file.get(), layout::kTimeAttribute, time);
  h5::write_attribute(file.get(), layout::kStepAttribute, static_cast<std::int64_t>(step));
  h5::close_file(file, path);
}

// "" when the first n_owned entries of every array exist; else what is wrong.
std::string check_store(const dem::ParticleStore& p, std::size_t n_owned, long step) {
  if (step < 0) return fmt::format("snapshot step {} is negative", step);
  const std::size_t shortest =
      std::min({p.gid.size(), p.x.size(), p.v.size(), p.w.size(), p.f.size(), p.radius.size(),
                p.mass.size(), p.material.size()});
  if (n_owned > shortest) {
    return fmt::format("snapshot step {}: {} owned particles but the store holds {}", step, n_owned,
                       shortest);
  }
  return {};
}

void remove_quietly(const fs::path& path) {
  std::error_code ignored;
  fs::remove(path, ignored);
}

} // namespace

SnapshotWriter::SnapshotWriter(const RunDirectory& run_dir, MPI_Comm comm, SnapshotMode mode)
    : run_(run_dir), comm_(comm), collective_(h5::kParallel && mode == SnapshotMode::automatic) {
  MPI_Comm_rank(comm_, &rank_);
}

void SnapshotWriter::record(std::vector<Entry>& entries, Entry e) {
  // A step written twice (say a final snapshot on a periodic one) is listed once, the latest.
  auto it = std::lower_bound(entries.begin(), entries.end(), e.step,
                             [](const Entry& a, long s) { return a.step < s; });
  if (it != entries.end() && it->step == e.step)
    *it = std::move(e);
  else
    entries.insert(it, std::move(e));
}

void SnapshotWriter::write(const dem::ParticleStore& p, std::size_t n_owned, long step,
                           double time) {
  throw_if_any_failed(check_store(p, n_owned, step), comm_);
  const std::uint64_t local = n_owned;
  std::uint64_t offset = 0, total = 0;
  MPI_Exscan(&local, &offset, 1, MPI_UINT64_T, MPI_SUM, comm_);
  if (rank_ == 0) offset = 0; // MPI_Exscan leaves rank 0's result undefined
  MPI_Allreduce(&local, &total, 1, MPI_UINT64_T, MPI_SUM, comm_);

  const std::string name = layout::particle_file_name(step);
  const fs::path final_path = run_.snapshots_dir() / name;
  const fs::path tmp = temp_path_collective(final_path, comm_);
  std::vector<ParticleColumn> columns = pack_particles(p, n_owned);
  try {
    if (collective_) {
      columns.push_back(connectivity(offset, local));
      std::string error;
      try {
        write_particle_file(tmp, columns, {offset, local, total}, step, time, comm_);
      } catch (const RunError& e) {
        error = e.what();
      }
      throw_if_any_failed(error, comm_);
    } else {
      columns = gather_to_root(columns, local, comm_);
      if (rank_ == 0) columns.push_back(connectivity(0, total));
      std::string error;
      if (rank_ == 0) {
        try {
          write_particle_file(tmp, columns, {0, total, total}, step, time, MPI_COMM_NULL);
        } catch (const RunError& e) {
          error = e.what();
        }
      }
      throw_if_root_failed(error, comm_);
    }
  } catch (const RunError&) {
    if (rank_ == 0) remove_quietly(tmp);
    throw;
  }
  commit_file_collective(tmp, final_path, comm_);

  std::string error;
  if (rank_ == 0) {
    record(particles_, {step, time, "snapshots/" + name, total, 0});
    try {
      write_particle_index();
    } catch (const RunError& e) {
      error = e.what();
    }
  }
  throw_if_root_failed(error, comm_);
}

void SnapshotWriter::write_mesh(const std::string& name, const std::vector<Vec3>& vertices,
                                const std::vector<std::array<int, 3>>& triangles, long step,
                                double time) {
  write_cell_set(name, vertices, triangles, layout::kMeshTriangles, false, step, time);
}

void SnapshotWriter::write_lines(const std::string& name, const std::vector<Vec3>& vertices,
                                 const std::vector<std::array<int, 2>>& segments, long step,
                                 double time) {
  write_cell_set(name, vertices, segments, layout::kMeshSegments, true, step, time);
}

// Both: rank 0 writes the file (atomically) and rewrites the series' XDMF index.
template <std::size_t K>
void SnapshotWriter::write_cell_set(const std::string& name, const std::vector<Vec3>& vertices,
                                    const std::vector<std::array<int, K>>& cells,
                                    const char* dataset, bool lines, long step, double time) {
  const bool good_name =
      !name.empty() && std::all_of(name.begin(), name.end(), [](unsigned char c) {
        return std::isalnum(c) || c == '_' || c == '-';
      });
  if (!good_name) {
    throw std::invalid_argument(
        fmt::format("mesh name '{}': use letters, digits, '_' and '-'", name));
  }
  if (step < 0) throw std::invalid_argument(fmt::format("snapshot step {} is negative", step));
  std::string error;
  if (rank_ == 0) {
    const std::string file = layout::mesh_file_name(name, step);
    const fs::path final_path = run_.snapshots_dir() / file;
    const fs::path tmp = temp_path_for(final_path);
    try {
      write_cells_file(tmp, vertices, cells, dataset, step, time);
      commit_file(tmp, final_path);
      record(meshes_[name],
             {step, time, "snapshots/" + file, vertices.size(), cells.size(), lines});
      write_mesh_index(name);
    } catch (const RunError& e) {
      remove_quietly(tmp);
      error = e.what();
    }
  }
  throw_if_root_failed(error, comm_);
}

void SnapshotWriter::write_particle_index() const {
  std::vector<XdmfGrid> grids;
  for (const Entry& e : particles_) grids.push_back(particle_grid(e.file, e.count, e.step, e.time));
  write_text_atomic(run_.particles_xdmf(), temporal_collection_xml("particles", grids));
}

void SnapshotWriter::write_mesh_index(const std::string& name) const {
  std::vector<XdmfGrid> grids;
  for (const Entry& e : meshes_.at(name)) {
    grids.push_back(e.lines ? lines_grid(e.file, e.count, e.cells, e.step, e.time)
                            : mesh_grid(e.file, e.count, e.cells, e.step, e.time));
  }
  write_text_atomic(run_.mesh_xdmf(name), temporal_collection_xml("mesh_" + name, grids));
}

} // namespace pstac::io
