#include "io/checkpoint.hpp"

#include "core/error.hpp"
#include "io/checkpoint_check.hpp"
#include "io/checkpoint_records.hpp"
#include "io/collective_error.hpp"
#include "io/h5_write.hpp"

#include <fmt/format.h>

namespace pstac::io {

namespace {

// Format version: bump when the record layout (dem/particle_record.hpp) changes. 3: with a
// checksum; 4: contact history of 9 words (the micro-slip branch state); 5: bonds of 13 words
// (the parallel bond's twist and bend).
constexpr std::int64_t kVersion = 5;

constexpr const char* kWhat = "pstac checkpoint";

std::vector<double> read_doubles(hid_t file, const std::string& name,
                                 const std::filesystem::path& path) {
  return io::read_doubles(file, name, path, kWhat);
}

double read_attribute(hid_t file, const char* name, const std::filesystem::path& path) {
  return io::read_attribute(file, name, path, kWhat);
}

// Inserter progress as doubles; the random stream's text is stored as its bytes.
std::vector<double> inserter_words(const dem::Inserter::State& s) {
  std::vector<double> w = {static_cast<double>(s.inserted), static_cast<double>(s.shortfall),
                           static_cast<double>(s.requested), s.done ? 1.0 : 0.0, s.next_batch};
  for (unsigned char c : s.rng) w.push_back(c);
  return w;
}

dem::Inserter::State inserter_state(const std::vector<double>& w) {
  dem::Inserter::State s;
  s.inserted = static_cast<long>(w.at(0));
  s.shortfall = static_cast<long>(w.at(1));
  s.requested = static_cast<long>(w.at(2));
  s.done = w.at(3) != 0.0;
  s.next_batch = w.at(4);
  for (std::size_t k = 5; k < w.size(); ++k) s.rng.push_back(static_cast<char>(w[k]));
  return s;
}

// The header values the checksum covers, in a fixed order.
constexpr const char* kHeader[] = {"time",      "steps", "next_gid",     "lost",
                                   "particles", "walls", "contributors", "inserters"};

} // namespace

void write_checkpoint(dem::Solver& solver, const std::filesystem::path& path) {
  MPI_Comm comm = solver.comm();
  int rank = 0, nranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &nranks);
  const std::size_t nw = solver.walls().size();
  const std::size_t nc = solver.contributors().size();
  const std::vector<double> records = gather_records(solver, all_parts(solver));

  std::string error;
  if (rank == 0) {
    try {
      const std::filesystem::path tmp = path.string() + ".tmp";
      {
        H5Handle f = h5::create_file(tmp, MPI_COMM_NULL);
        h5::write_attribute(f.get(), "version", kVersion);
        h5::write_attribute(f.get(), "time", solver.time);
        h5::write_attribute(f.get(), "steps", static_cast<std::int64_t>(solver.steps));
        h5::write_attribute(f.get(), "next_gid", solver.next_gid());
        h5::write_attribute(f.get(), "lost", static_cast<std::int64_t>(solver.lost()));
        h5::write_attribute(f.get(), "particles", solver.particle_count());
        h5::write_attribute(f.get(), "walls", static_cast<std::int64_t>(nw));
        h5::write_attribute(f.get(), "contributors", static_cast<std::int64_t>(nc));
        h5::write_attribute(f.get(), "inserters",
                            static_cast<std::int64_t>(solver.inserters().size()));
        h5::write_attribute(f.get(), "ranks", static_cast<std::int64_t>(nranks));
        write_doubles(f.get(), "records", records);
        std::vector<double> walls;
        for (const dem::Wall& w : solver.walls())
          walls.insert(walls.end(), {w.point.x, w.point.y, w.point.z});
        write_doubles(f.get(), "wall_points", walls);
        std::vector<std::vector<double>> ins;
        for (std::size_t k = 0; k < solver.inserters().size(); ++k) {
          ins.push_back(inserter_words(solver.inserters()[k].state()));
          write_doubles(f.get(), "inserter_" + std::to_string(k), ins.back());
        }
        std::vector<double> head;
        for (const char* name : kHeader) head.push_back(read_attribute(f.get(), name, tmp));
        write_checksum(f.get(), checkpoint_digest(head, records, walls, ins));
        h5::close_file(f, tmp);
      }
      std::filesystem::rename(tmp, path);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  throw_if_root_failed(error, comm);
}

void read_checkpoint(dem::Solver& solver, const std::filesystem::path& path) {
  MPI_Comm comm = solver.comm();
  std::string error;
  std::vector<double> records, walls;
  std::vector<std::vector<double>> inserters;
  double head[5] = {0, 0, 0, 0, 0};
  try {
    if (!std::filesystem::exists(path))
      throw InputError(fmt::format("restart file {} does not exist", path.string()));
    H5Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    if (!f.valid()) throw InputError(fmt::format("{}: not an HDF5 file", path.string()));
    if (read_attribute(f.get(), "version", path) != kVersion)
      throw InputError(fmt::format("{}: checkpoint format version differs from this pstac's ({})",
                                   path.string(), kVersion));
    auto expect = [&](const char* what, std::size_t have) {
      const double n = read_attribute(f.get(), what, path);
      if (n != static_cast<double>(have))
        throw InputError(fmt::format("{}: the checkpoint has {} {}, this configuration {}",
                                     path.string(), n, what, have));
    };
    expect("walls", solver.walls().size());
    expect("contributors", solver.contributors().size());
    expect("inserters", solver.inserters().size());
    std::vector<double> header;
    for (const char* name : kHeader) header.push_back(read_attribute(f.get(), name, path));
    std::copy(header.begin(), header.begin() + 4, head);
    records = read_doubles(f.get(), "records", path);
    walls = read_doubles(f.get(), "wall_points", path);
    for (std::size_t k = 0; k < solver.inserters().size(); ++k)
      inserters.push_back(read_doubles(f.get(), "inserter_" + std::to_string(k), path));
    check_checksum(f.get(), checkpoint_digest(header, records, walls, inserters), path, kWhat);
    if (walls.size() != 3 * solver.walls().size())
      throw InputError(fmt::format("{}: {} wall coordinates for {} walls", path.string(),
                                   walls.size(), solver.walls().size()));
    RecordLayout layout;
    layout.walls = solver.walls().size();
    layout.contributors = solver.contributors().size();
    layout.materials = solver.materials().count();
    layout.domain = solver.domain();
    layout.particles = static_cast<std::int64_t>(header[4]);
    if (const std::string bad = check_records(records, layout); !bad.empty())
      throw InputError(fmt::format("{}: {}", path.string(), bad));
    for (const auto& w : inserters)
      if (w.size() < 5)
        throw InputError(fmt::format("{}: an inserter's state is cut short", path.string()));
  } catch (const std::exception& e) {
    error = e.what();
  }
  throw_if_any_failed(error, comm);

  RecordShare mine = share_records(solver, records, all_parts(solver));
  const std::size_t nw = solver.walls().size();
  for (std::size_t w = 0; w < nw; ++w)
    solver.walls()[w].point = {walls.at(3 * w), walls.at(3 * w + 1), walls.at(3 * w + 2)};
  for (std::size_t k = 0; k < inserters.size(); ++k)
    solver.inserters()[k].set_state(inserter_state(inserters[k]));
  for (const auto& c : solver.contributors()) c->restart_at(head[0], solver.settings().dt);
  solver.restore(std::move(mine.owned), std::move(mine.walls), std::move(mine.rows), head[0],
                 static_cast<long>(head[1]), static_cast<std::int64_t>(head[2]),
                 static_cast<long>(head[3]));
}

} // namespace pstac::io
