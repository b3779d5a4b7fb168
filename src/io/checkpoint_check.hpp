// Checks a checkpoint before a restart trusts it: its checksum, the structure of its particle
// records (every count within the file), finite state and that the particles fit the
// configuration they are restarted into (domain, materials).
#pragma once

#include "dem/domain.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace pstac::io {

// FNV-1a (64 bit) over the bytes of every dataset and header value of a checkpoint, in a fixed
// order: a flipped bit anywhere in them changes it.
std::uint64_t checkpoint_digest(const std::vector<double>& head, const std::vector<double>& records,
                                const std::vector<double>& walls,
                                const std::vector<std::vector<double>>& inserters);

// What the records must fit: the configuration's walls, contributors (meshes), materials and
// domain, and the particle count the file's header states.
struct RecordLayout {
  std::size_t walls = 0, contributors = 0;
  int materials = 0;
  dem::Domain domain;
  std::int64_t particles = 0;
};

// Walks the records without trusting any count in them; returns "" when they are sound, else
// what is wrong with the first bad record (its index and the field).
std::string check_records(const std::vector<double>& records, const RecordLayout& layout);

} // namespace pstac::io
