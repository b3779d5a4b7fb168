#include "io/checkpoint.hpp"

#include "core/error.hpp"
#include "dem/particle_record.hpp"
#include "io/checkpoint_check.hpp"
#include "io/collective_error.hpp"
#include "io/h5_write.hpp"

#include <fmt/format.h>
#include <numeric>
#include <unordered_set>

namespace pstac::io {

namespace {

// Format version: bump when the record layout (dem/particle_record.hpp) changes. 3: with a
// checksum; 4: contact history of 9 words (the micro-slip branch state).
constexpr std::int64_t kVersion = 4;

void write_doubles(hid_t file, const std::string& name, const std::vector<double>& v) {
  H5Handle d = h5::create_dataset(file, name, H5T_IEEE_F64LE, v.size(), 1);
  h5::write_rows(d.get(), H5T_NATIVE_DOUBLE, v.data(), 0, v.size(), 1, false);
}

std::vector<double> read_doubles(hid_t file, const std::string& name,
                                 const std::filesystem::path& path) {
  H5Handle d(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid())
    throw InputError(fmt::format("{}: not a pstac checkpoint (no {})", path.string(), name));
  H5Handle s(H5Dget_space(d.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(s.get());
  std::vector<double> v(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  if (n > 0 && H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw RunError(fmt::format("{}: cannot read {}", path.string(), name));
  return v;
}

double read_attribute(hid_t file, const char* name, const std::filesystem::path& path) {
  if (H5Aexists(file, name) <= 0)
    throw InputError(
        fmt::format("{}: not a pstac checkpoint (no attribute {})", path.string(), name));
  H5Handle a(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
  double v = 0.0;
  H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v);
  return v;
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

// The checksum as two 32-bit halves: attributes are read back as doubles, exact below 2^53.
void write_checksum(hid_t file, std::uint64_t h) {
  h5::write_attribute(file, "checksum_hi", static_cast<std::int64_t>(h >> 32));
  h5::write_attribute(file, "checksum_lo", static_cast<std::int64_t>(h & 0xffffffffULL));
}

} // namespace

void write_checkpoint(dem::Solver& solver, const std::filesystem::path& path) {
  MPI_Comm comm = solver.comm();
  int rank = 0, nranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &nranks);
  const auto& P = solver.particles;
  const std::size_t nw = solver.walls().size();
  const auto& contributors = solver.contributors();
  const std::size_t nc = contributors.size();

  // Each owned particle as a migration record: state, wall and pair history, mesh springs.
  std::unordered_set<std::int64_t> gids;
  for (const std::int32_t i : solver.owned_indices()) gids.insert(P.gid[i]);
  std::vector<std::unordered_map<std::int64_t, std::vector<double>>> extra_state(nc);
  for (std::size_t c = 0; c < nc; ++c) contributors[c]->take_particle_state(gids, extra_state[c]);
  const dem::NeighborList& list = solver.neighbor_list();
  const auto& hist = solver.pair_history();
  std::vector<double> mine;
  std::vector<std::int64_t> partners;
  std::vector<dem::ContactHistory> row;
  std::vector<std::vector<double>> extra(nc);
  for (const std::int32_t i : solver.owned_indices()) {
    partners.clear();
    row.clear();
    if (!hist.empty() && static_cast<std::size_t>(i) < list.rows())
      for (std::int32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k)
        if (!dem::at_rest(hist[k])) {
          partners.push_back(P.gid[list.neighbors[k]]);
          row.push_back(hist[k]);
        }
    for (std::size_t c = 0; c < nc; ++c) {
      auto it = extra_state[c].find(P.gid[i]);
      extra[c] = it == extra_state[c].end() ? std::vector<double>{} : it->second;
    }
    const std::span<const dem::ContactHistory> walls(solver.wall_history().data() + i * nw, nw);
    dem::pack_migrant(P, i, walls, partners, row, extra, mine);
  }
  // The springs go back: writing a checkpoint must not change the run.
  for (std::size_t c = 0; c < nc; ++c)
    for (auto& [gid, words] : extra_state[c]) contributors[c]->put_particle_state(gid, words);

  const int count = static_cast<int>(mine.size());
  std::vector<int> counts(nranks), offsets(nranks, 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  std::partial_sum(counts.begin(), counts.end() - 1, offsets.begin() + 1);
  std::vector<double> records(rank == 0 ? offsets.back() + counts.back() : 0);
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, records.data(), counts.data(), offsets.data(),
              MPI_DOUBLE, 0, comm);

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
  int rank = 0, nranks = 1;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &nranks);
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
    const std::uint64_t sum =
        (static_cast<std::uint64_t>(read_attribute(f.get(), "checksum_hi", path)) << 32) |
        static_cast<std::uint64_t>(read_attribute(f.get(), "checksum_lo", path));
    if (sum != checkpoint_digest(header, records, walls, inserters))
      throw InputError(fmt::format("{}: the checksum does not match its contents: the file is "
                                   "damaged (or was changed after it was written)",
                                   path.string()));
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

  const std::size_t nw = solver.walls().size();
  const std::size_t nc = solver.contributors().size();
  dem::ParticleStore all;
  std::vector<dem::ContactHistory> all_walls;
  dem::ContactRows all_rows;
  std::vector<std::vector<std::pair<std::int64_t, std::vector<double>>>> extra(nc);
  for (std::size_t q = 0; q < records.size();)
    q += dem::unpack_migrant(records.data() + q, nw, all, all_walls, all_rows, nc,
                             [&](std::size_t c, std::int64_t gid, std::span<const double> w) {
                               extra[c].emplace_back(gid, std::vector<double>(w.begin(), w.end()));
                             });
  // Share the particles out by position in the file; the first rebuild sorts them out.
  std::vector<std::int32_t> keep;
  for (std::size_t k = 0; k < all.size(); ++k)
    if (static_cast<int>(k % nranks) == rank) keep.push_back(static_cast<std::int32_t>(k));
  dem::ParticleStore mine;
  std::vector<dem::ContactHistory> mine_walls;
  dem::ContactRows mine_rows;
  std::vector<double> rec;
  std::unordered_set<std::int64_t> kept_gids;
  for (const std::int32_t k : keep) {
    rec.clear();
    dem::pack_state(all, k, {}, rec);
    dem::unpack_state(rec.data(), mine);
    mine_walls.insert(mine_walls.end(), all_walls.begin() + k * nw,
                      all_walls.begin() + (k + 1) * nw);
    for (std::int32_t e = all_rows.begin(k); e < all_rows.end(k); ++e)
      mine_rows.add(all_rows.partner(e), all_rows.history(e));
    mine_rows.end_row();
    kept_gids.insert(all.gid[k]);
  }
  for (std::size_t c = 0; c < nc; ++c)
    for (const auto& [gid, words] : extra[c])
      if (kept_gids.count(gid)) solver.contributors()[c]->put_particle_state(gid, words);
  for (std::size_t w = 0; w < nw; ++w)
    solver.walls()[w].point = {walls.at(3 * w), walls.at(3 * w + 1), walls.at(3 * w + 2)};
  for (std::size_t k = 0; k < inserters.size(); ++k)
    solver.inserters()[k].set_state(inserter_state(inserters[k]));
  for (const auto& c : solver.contributors()) c->restart_at(head[0], solver.settings().dt);
  solver.restore(std::move(mine), std::move(mine_walls), std::move(mine_rows), head[0],
                 static_cast<long>(head[1]), static_cast<std::int64_t>(head[2]),
                 static_cast<long>(head[3]));
}

} // namespace pstac::io
