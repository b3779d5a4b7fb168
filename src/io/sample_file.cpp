#include "io/sample_file.hpp"

#include "core/error.hpp"
#include "dem/bonds.hpp"
#include "io/checkpoint_check.hpp"
#include "io/checkpoint_records.hpp"
#include "io/collective_error.hpp"
#include "io/h5_write.hpp"

#include <fmt/format.h>
#include <sstream>

namespace pstac::io {

namespace {

constexpr const char* kWhat = "pstac sample file";
constexpr std::int64_t kVersion = 1;
// The header values the checksum covers, in a fixed order.
constexpr const char* kHeader[] = {"sample_version", "next_gid", "particles", "bonded"};

// Index of the solver's BondSet among its contributors (none: size()).
std::size_t bond_index(const dem::Solver& solver) {
  const auto& c = solver.contributors();
  for (std::size_t k = 0; k < c.size(); ++k)
    if (dynamic_cast<const dem::BondSet*>(c[k].get())) return k;
  return c.size();
}

std::vector<double> names_words(const dem::MaterialTable& m) {
  std::vector<double> w;
  for (const auto& mat : m.materials) {
    for (unsigned char c : mat.name) w.push_back(c);
    w.push_back('\n');
  }
  return w;
}

std::vector<std::string> names_of(const std::vector<double>& w) {
  std::vector<std::string> out(1);
  for (double c : w) {
    if (c == '\n')
      out.emplace_back();
    else
      out.back().push_back(static_cast<char>(c));
  }
  out.pop_back();
  return out;
}

std::vector<double> geometry_words(const SampleGeometry& g) {
  return {g.base.x, g.base.y, g.base.z, g.axis.x, g.axis.y, g.axis.z, g.radius, g.height};
}

struct SampleFile {
  std::vector<double> head, records, geometry, names;
};

SampleFile read_file(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path))
    throw InputError(fmt::format("sample file {} does not exist", path.string()));
  H5Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw InputError(fmt::format("{}: not an HDF5 file", path.string()));
  SampleFile s;
  for (const char* name : kHeader) s.head.push_back(read_attribute(f.get(), name, path, kWhat));
  if (s.head[0] != kVersion)
    throw InputError(fmt::format("{}: sample format version {} differs from this pstac's ({})",
                                 path.string(), s.head[0], kVersion));
  s.records = read_doubles(f.get(), "records", path, kWhat);
  s.geometry = read_doubles(f.get(), "geometry", path, kWhat);
  s.names = read_doubles(f.get(), "material_names", path, kWhat);
  check_checksum(f.get(), checkpoint_digest(s.head, s.records, s.geometry, {s.names}), path, kWhat);
  if (s.geometry.size() != 8)
    throw InputError(fmt::format("{}: the sample geometry is cut short", path.string()));
  return s;
}

// The solver's material index of each of the file's materials (-1: absent here).
std::vector<int> material_map(const std::vector<std::string>& file_names,
                              const dem::MaterialTable& mats) {
  std::vector<int> map;
  for (const std::string& n : file_names) {
    int found = -1;
    for (int k = 0; k < mats.count(); ++k)
      if (mats.materials[k].name == n) found = k;
    map.push_back(found);
  }
  return map;
}

} // namespace

void write_sample(dem::Solver& solver, const std::filesystem::path& path,
                  const SampleGeometry& geometry) {
  RecordParts parts;
  parts.walls = false;
  const std::size_t b = bond_index(solver);
  if (b < solver.contributors().size()) parts.contributors.push_back(b);
  const std::vector<double> records = gather_records(solver, parts);
  int rank = 0;
  MPI_Comm_rank(solver.comm(), &rank);
  std::string error;
  if (rank == 0) {
    try {
      const std::filesystem::path tmp = path.string() + ".tmp";
      {
        H5Handle f = h5::create_file(tmp, MPI_COMM_NULL);
        const std::vector<double> head = {
            static_cast<double>(kVersion), static_cast<double>(solver.next_gid()),
            static_cast<double>(solver.particle_count()), parts.contributors.empty() ? 0.0 : 1.0};
        for (std::size_t k = 0; k < head.size(); ++k)
          h5::write_attribute(f.get(), kHeader[k], head[k]);
        write_doubles(f.get(), "records", records);
        const std::vector<double> geo = geometry_words(geometry),
                                  names = names_words(solver.materials());
        write_doubles(f.get(), "geometry", geo);
        write_doubles(f.get(), "material_names", names);
        write_checksum(f.get(), checkpoint_digest(head, records, geo, {names}));
        h5::close_file(f, tmp);
      }
      std::filesystem::rename(tmp, path);
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  throw_if_root_failed(error, solver.comm());
}

SampleGeometry read_sample(dem::Solver& solver, const std::filesystem::path& path) {
  SampleFile s;
  std::vector<int> map;
  RecordParts parts;
  parts.walls = false;
  std::string error;
  try {
    s = read_file(path);
    const bool bonded = s.head[3] != 0.0;
    const std::size_t b = bond_index(solver);
    if (bonded && b == solver.contributors().size())
      throw InputError(
          fmt::format("{}: the sample is bonded: enable [bonds] to take its bonds", path.string()));
    if (bonded) parts.contributors.push_back(b);
    const std::vector<std::string> names = names_of(s.names);
    map = material_map(names, solver.materials());
    RecordLayout layout;
    layout.walls = 0;
    layout.contributors = parts.contributors.size();
    layout.materials = static_cast<int>(names.size());
    layout.domain = solver.domain();
    layout.particles = static_cast<std::int64_t>(s.head[2]);
    if (const std::string bad = check_records(s.records, layout); !bad.empty())
      throw InputError(fmt::format("{}: {}", path.string(), bad));
    if (solver.particle_count() != 0)
      throw InputError(fmt::format("{}: a sample is loaded into an empty solver, this one has "
                                   "{} particles ([insert.*] sections fill it too)",
                                   path.string(), solver.particle_count()));
  } catch (const std::exception& e) {
    error = e.what();
  }
  throw_input_if_any_failed(error, solver.comm());

  RecordShare mine = share_records(solver, s.records, parts);
  error.clear();
  for (auto& m : mine.owned.material) {
    if (map[m] < 0 && error.empty())
      error = fmt::format("{}: the sample's grains are of material '{}', which this "
                          "configuration does not define",
                          path.string(), names_of(s.names)[m]);
    m = std::max(map[m], 0);
  }
  throw_input_if_any_failed(error, solver.comm());
  solver.restore(std::move(mine.owned), std::move(mine.walls), std::move(mine.rows), 0.0, 0,
                 static_cast<std::int64_t>(s.head[1]), 0);
  const std::vector<double>& g = s.geometry;
  return {{g[0], g[1], g[2]}, {g[3], g[4], g[5]}, g[6], g[7]};
}

} // namespace pstac::io
