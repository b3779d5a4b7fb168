// The particle records that checkpoints and sample files store: each owned particle with its
// contact history and chosen bodies' per-particle state, gathered onto rank 0 and shared back.
#pragma once

#include "dem/solver.hpp"
#include "io/h5_handle.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pstac::io {

// Which parts of a particle's state the records carry: its wall springs or none, and the
// per-particle state of the listed contributors (solver indices), in that order.
struct RecordParts {
  bool walls = true;
  std::vector<std::size_t> contributors;
};
// Everything: every wall and every contributor (a checkpoint).
RecordParts all_parts(const dem::Solver& solver);

// Collective: the records of every rank's owned particles, on rank 0 (empty elsewhere).
// Writing them does not change the run (the contributors get their state back).
std::vector<double> gather_records(dem::Solver& solver, const RecordParts& parts);

// This rank's share of the particles of `records` (laid out by `parts`, every rank holding
// all of them): every nranks-th record, its pair springs, its wall springs (zero where the
// records carry none) and its contributor blocks handed to solver contributor
// parts.contributors[c]. The first rebuild moves the particles to their blocks' owners.
struct RecordShare {
  dem::ParticleStore owned;
  std::vector<dem::ContactHistory> walls;
  dem::ContactRows rows;
};
RecordShare share_records(dem::Solver& solver, const std::vector<double>& records,
                          const RecordParts& parts);

// A 1-D double dataset, written whole and read whole; an attribute read as a double. Reading
// throws InputError naming `path` when the dataset or attribute is missing ("not a `what`").
void write_doubles(hid_t file, const std::string& name, const std::vector<double>& v);
std::vector<double> read_doubles(hid_t file, const std::string& name,
                                 const std::filesystem::path& path, const char* what);
double read_attribute(hid_t file, const char* name, const std::filesystem::path& path,
                      const char* what);

// The file's checksum as two 32-bit halves (attributes are read back as doubles, exact below
// 2^53); the check throws InputError naming `path` when the stored one is not `expected`.
void write_checksum(hid_t file, std::uint64_t checksum);
void check_checksum(hid_t file, std::uint64_t expected, const std::filesystem::path& path,
                    const char* what);

} // namespace pstac::io
