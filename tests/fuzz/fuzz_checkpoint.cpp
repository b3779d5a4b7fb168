// Fuzz target: the checkpoint's particle records. The bytes are read as doubles (as a
// records dataset would be); the validator must never read past them, and records it passes
// must unpack within their length (what read_checkpoint relies on).
#include "dem/particle_record.hpp"
#include "fuzz_target.hpp"
#include "io/checkpoint_check.hpp"

#include <cstdlib>
#include <cstring>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  // The first byte picks the layout: walls 0-3, contributors 0-1.
  pstac::io::RecordLayout layout;
  layout.walls = data[0] & 3;
  layout.contributors = (data[0] >> 2) & 1;
  layout.materials = 2;
  layout.domain.lo = {-1, -1, -1};
  layout.domain.hi = {1, 1, 1};
  std::vector<double> records((size - 1) / sizeof(double));
  if (!records.empty()) std::memcpy(records.data(), data + 1, records.size() * sizeof(double));
  // The header count: whatever the records hold, found by a first pass with a wrong count.
  layout.particles = -1;
  const std::string first = pstac::io::check_records(records, layout);
  const auto at = first.rfind(" particle records where");
  if (at == std::string::npos) return 0; // refused for a reason of its own
  layout.particles = std::atoll(first.c_str());
  if (!pstac::io::check_records(records, layout).empty()) std::abort(); // not deterministic
  pstac::dem::ParticleStore p;
  std::vector<pstac::dem::ContactHistory> walls;
  pstac::dem::ContactRows rows;
  for (std::size_t q = 0; q < records.size();) {
    const std::size_t n = pstac::dem::unpack_migrant(
        records.data() + q, layout.walls, p, walls, rows, layout.contributors,
        [&](std::size_t, std::int64_t, std::span<const double> w) {
          if (w.data() + w.size() > records.data() + records.size()) std::abort();
        });
    q += n;
    if (q > records.size()) std::abort(); // the validator let a record run past the end
  }
  return 0;
}
