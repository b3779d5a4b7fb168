// SnapshotWriter: particle and mesh states as HDF5 files under snapshots/, indexed by XDMF.
#pragma once

#include "core/vec3.hpp"
#include "dem/particles.hpp"
#include "io/run_directory.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <mpi.h>
#include <string>
#include <vector>

namespace pstac::io {

enum class SnapshotMode {
  automatic, // collective MPI-IO writes where HDF5 is parallel, else gather to rank 0
  gather,    // always gather to rank 0 (the serial-HDF5 path, selectable for tests)
};

// Every call is collective over `comm`, with the same step and time on every rank. Each write
// replaces the file of that step and then rewrites the XDMF index (particles.xdmf,
// mesh_<name>.xdmf) atomically, listing every snapshot this writer has written, so ParaView can
// open the series while the run goes on.
class SnapshotWriter {
public:
  SnapshotWriter(const RunDirectory& run_dir, MPI_Comm comm,
                 SnapshotMode mode = SnapshotMode::automatic);

  // Writes snapshots/particles_<step, 6 digits>.h5 with the first `n_owned` particles of each
  // rank's store (owned particles come first; ghosts after them are skipped), in rank order.
  // Throws RunError on every rank when any rank fails.
  void write(const dem::ParticleStore& p, std::size_t n_owned, long step, double time);

  // Writes snapshots/mesh_<name>_<step>.h5 from rank 0 (meshes are the same on every rank).
  // `name` may hold letters, digits, '_' and '-'; triangles index `vertices` from 0.
  void write_mesh(const std::string& name, const std::vector<Vec3>& vertices,
                  const std::vector<std::array<int, 3>>& triangles, long step, double time);

  // Writes snapshots/mesh_<name>_<step>.h5 and mesh_<name>.xdmf with line segments (pairs of
  // vertex indices), e.g. the bonds between grains; from rank 0, which holds them all.
  void write_lines(const std::string& name, const std::vector<Vec3>& vertices,
                   const std::vector<std::array<int, 2>>& segments, long step, double time);

  bool collective() const { return collective_; } // true: parallel HDF5 writes

private:
  struct Entry {
    long step;
    double time;
    std::string file; // relative to the run directory
    std::uint64_t count, cells;
    bool lines = false; // segments, not triangles
  };
  static void record(std::vector<Entry>& entries, Entry e);
  template <std::size_t K>
  void write_cell_set(const std::string& name, const std::vector<Vec3>& vertices,
                      const std::vector<std::array<int, K>>& cells, const char* dataset, bool lines,
                      long step, double time);
  void write_particle_index() const;
  void write_mesh_index(const std::string& name) const;

  RunDirectory run_;
  MPI_Comm comm_;
  int rank_ = 0;
  bool collective_ = false;
  // Held on rank 0 only, which writes the XDMF indexes.
  std::vector<Entry> particles_;
  std::map<std::string, std::vector<Entry>> meshes_;
};

} // namespace pstac::io
