#include "io/checkpoint_check.hpp"

#include "dem/particle_record.hpp"

#include <cmath>
#include <cstring>
#include <fmt/format.h>

namespace pstac::io {

namespace {

void mix(std::uint64_t& h, const std::vector<double>& v) {
  const auto n = static_cast<std::uint64_t>(v.size());
  const auto* bytes = reinterpret_cast<const unsigned char*>(&n);
  for (std::size_t k = 0; k < sizeof n; ++k) h = (h ^ bytes[k]) * 1099511628211ULL;
  bytes = reinterpret_cast<const unsigned char*>(v.data());
  for (std::size_t k = 0; k < v.size() * sizeof(double); ++k) h = (h ^ bytes[k]) * 1099511628211ULL;
}

// A count stored as a double: a finite whole number in [0, limit].
bool is_count(double v, double limit) {
  return std::isfinite(v) && v >= 0 && v <= limit && v == std::floor(v);
}

} // namespace

std::uint64_t checkpoint_digest(const std::vector<double>& head, const std::vector<double>& records,
                                const std::vector<double>& walls,
                                const std::vector<std::vector<double>>& inserters) {
  std::uint64_t h = 1469598103934665603ULL;
  mix(h, head);
  mix(h, records);
  mix(h, walls);
  for (const auto& w : inserters) mix(h, w);
  return h;
}

std::string check_records(const std::vector<double>& records, const RecordLayout& layout) {
  const std::size_t size = records.size();
  const double* in = records.data();
  std::int64_t n = 0;
  // A particle may have left through an open side by a step's travel; allow a margin of a
  // tenth of the box.
  const Vec3 margin = layout.domain.length() * 0.1;
  const dem::Domain wide{layout.domain.lo - margin, layout.domain.hi + margin};
  for (std::size_t q = 0; q < size; ++n) {
    auto bad = [&](const std::string& what) {
      return fmt::format("particle record {} (word {}): {}", n, q, what);
    };
    const std::size_t fixed = dem::kStateWords + layout.walls * dem::kHistoryWords + 1;
    if (size - q < fixed) return bad("the record is cut short");
    for (int k = 0; k < dem::kStateWords; ++k)
      if (!std::isfinite(in[q + k])) return bad(fmt::format("state word {} is not finite", k));
    const Vec3 x{in[q + 1], in[q + 2], in[q + 3]};
    const double radius = in[q + 16], mass = in[q + 17], inertia = in[q + 18];
    if (!is_count(in[q], 9007199254740992.0)) return bad("its id is not a whole number");
    if (!(radius > 0) || !(mass > 0) || !(inertia > 0))
      return bad(fmt::format("radius {}, mass {}, inertia {}: each must be positive", radius, mass,
                             inertia));
    if (!is_count(in[q + 20], 4294967295.0)) return bad("its flags are not a 32-bit word");
    if (!is_count(in[q + 19], layout.materials - 1))
      return bad(fmt::format("material {} is not one of this configuration's {}", in[q + 19],
                             layout.materials));
    if (!wide.inside(x))
      return bad(fmt::format("position ({:.4g}, {:.4g}, {:.4g}) m lies outside this "
                             "configuration's [domain]: the checkpoint is from another set-up",
                             x.x, x.y, x.z));
    for (std::size_t k = dem::kStateWords; k < fixed - 1; ++k)
      if (!std::isfinite(in[q + k])) return bad("a wall contact history is not finite");
    q += fixed - 1;
    const double pairs = in[q++];
    if (!is_count(pairs, static_cast<double>(size - q) / (1 + dem::kHistoryWords)))
      return bad(fmt::format("{} pair contacts do not fit the file", pairs));
    for (std::size_t k = 0; k < static_cast<std::size_t>(pairs) * (1 + dem::kHistoryWords); ++k)
      if (!std::isfinite(in[q + k])) return bad("a pair contact history is not finite");
    for (std::size_t k = 0; k < static_cast<std::size_t>(pairs); ++k)
      if (!is_count(in[q + k * (1 + dem::kHistoryWords)], 9007199254740992.0))
        return bad("a contact partner's id is not a whole number");
    q += static_cast<std::size_t>(pairs) * (1 + dem::kHistoryWords);
    for (std::size_t c = 0; c < layout.contributors; ++c) {
      if (q >= size) return bad("the mesh state is cut short");
      const double len = in[q++];
      if (!is_count(len, static_cast<double>(size - q)))
        return bad(fmt::format("a mesh state of {} words does not fit the file", len));
      q += static_cast<std::size_t>(len);
    }
  }
  if (n != layout.particles)
    return fmt::format("{} particle records where the header says {}", n, layout.particles);
  return {};
}

} // namespace pstac::io
