#include "io/checkpoint_records.hpp"

#include "core/error.hpp"
#include "dem/particle_record.hpp"
#include "io/h5_write.hpp"
#include "parallel/gather.hpp"

#include <fmt/format.h>
#include <numeric>
#include <unordered_set>

namespace pstac::io {

RecordParts all_parts(const dem::Solver& solver) {
  RecordParts parts;
  parts.contributors.resize(solver.contributors().size());
  std::iota(parts.contributors.begin(), parts.contributors.end(), std::size_t{0});
  return parts;
}

std::vector<double> gather_records(dem::Solver& solver, const RecordParts& parts) {
  MPI_Comm comm = solver.comm();
  const auto& P = solver.particles;
  const std::size_t nw = solver.walls().size(), kept_walls = parts.walls ? nw : 0;
  const auto& contributors = solver.contributors();
  const std::size_t nc = parts.contributors.size();

  // Each owned particle as a migration record: state, wall and pair history, body state.
  std::unordered_set<std::int64_t> gids;
  for (const std::int32_t i : solver.owned_indices()) gids.insert(P.gid[i]);
  std::vector<std::unordered_map<std::int64_t, std::vector<double>>> extra_state(nc);
  for (std::size_t c = 0; c < nc; ++c)
    contributors[parts.contributors[c]]->take_particle_state(gids, extra_state[c]);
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
    const std::span<const dem::ContactHistory> walls(solver.wall_history().data() + i * nw,
                                                     kept_walls);
    dem::pack_migrant(P, i, walls, partners, row, extra, mine);
  }
  // The state goes back: writing a file must not change the run.
  for (std::size_t c = 0; c < nc; ++c)
    for (auto& [gid, words] : extra_state[c])
      contributors[parts.contributors[c]]->put_particle_state(gid, words);

  return parallel::gather_doubles(mine, comm, 0);
}

RecordShare share_records(dem::Solver& solver, const std::vector<double>& records,
                          const RecordParts& parts) {
  int rank = 0, nranks = 1;
  MPI_Comm_rank(solver.comm(), &rank);
  MPI_Comm_size(solver.comm(), &nranks);
  const std::size_t nw = solver.walls().size(), file_walls = parts.walls ? nw : 0;
  const std::size_t nc = parts.contributors.size();
  dem::ParticleStore all;
  std::vector<dem::ContactHistory> all_walls;
  dem::ContactRows all_rows;
  std::vector<std::vector<std::pair<std::int64_t, std::vector<double>>>> extra(nc);
  for (std::size_t q = 0; q < records.size();) {
    q += dem::unpack_migrant(records.data() + q, file_walls, all, all_walls, all_rows, nc,
                             [&](std::size_t c, std::int64_t gid, std::span<const double> w) {
                               extra[c].emplace_back(gid, std::vector<double>(w.begin(), w.end()));
                             });
    if (!parts.walls) all_walls.resize(all_walls.size() + nw); // springs at rest
  }
  RecordShare out;
  std::vector<double> rec;
  std::unordered_set<std::int64_t> kept_gids;
  for (std::size_t k = 0; k < all.size(); ++k) {
    if (static_cast<int>(k % nranks) != rank) continue;
    rec.clear();
    dem::pack_state(all, k, {}, rec);
    dem::unpack_state(rec.data(), out.owned);
    out.walls.insert(out.walls.end(), all_walls.begin() + k * nw, all_walls.begin() + (k + 1) * nw);
    for (std::int32_t e = all_rows.begin(k); e < all_rows.end(k); ++e)
      out.rows.add(all_rows.partner(e), all_rows.history(e));
    out.rows.end_row();
    kept_gids.insert(all.gid[k]);
  }
  for (std::size_t c = 0; c < nc; ++c)
    for (const auto& [gid, words] : extra[c])
      if (kept_gids.count(gid))
        solver.contributors()[parts.contributors[c]]->put_particle_state(gid, words);
  return out;
}

void write_doubles(hid_t file, const std::string& name, const std::vector<double>& v) {
  H5Handle d = h5::create_dataset(file, name, H5T_IEEE_F64LE, v.size(), 1);
  h5::write_rows(d.get(), H5T_NATIVE_DOUBLE, v.data(), 0, v.size(), 1, false);
}

std::vector<double> read_doubles(hid_t file, const std::string& name,
                                 const std::filesystem::path& path, const char* what) {
  H5Handle d(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) throw InputError(fmt::format("{}: not a {} (no {})", path.string(), what, name));
  H5Handle s(H5Dget_space(d.get()), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(s.get());
  std::vector<double> v(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  if (n > 0 && H5Dread(d.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    throw RunError(fmt::format("{}: cannot read {}", path.string(), name));
  return v;
}

double read_attribute(hid_t file, const char* name, const std::filesystem::path& path,
                      const char* what) {
  if (H5Aexists(file, name) <= 0)
    throw InputError(fmt::format("{}: not a {} (no attribute {})", path.string(), what, name));
  H5Handle a(H5Aopen(file, name, H5P_DEFAULT), H5Aclose);
  double v = 0.0;
  H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v);
  return v;
}

void write_checksum(hid_t file, std::uint64_t checksum) {
  h5::write_attribute(file, "checksum_hi", static_cast<std::int64_t>(checksum >> 32));
  h5::write_attribute(file, "checksum_lo", static_cast<std::int64_t>(checksum & 0xffffffffULL));
}

void check_checksum(hid_t file, std::uint64_t expected, const std::filesystem::path& path,
                    const char* what) {
  const std::uint64_t stored =
      (static_cast<std::uint64_t>(read_attribute(file, "checksum_hi", path, what)) << 32) |
      static_cast<std::uint64_t>(read_attribute(file, "checksum_lo", path, what));
  if (stored != expected)
    throw InputError(fmt::format("{}: the checksum does not match its contents: the file is "
                                 "damaged (or was changed after it was written)",
                                 path.string()));
}

} // namespace pstac::io
