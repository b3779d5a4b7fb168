#include "dem/contact_rows.hpp"

namespace pstac::dem {

void ContactRows::clear() {
  offsets_.assign(1, 0);
  partner_.clear();
  hist_.clear();
}

void ContactRows::permute(const std::vector<std::int32_t>& order) {
  ContactRows out;
  out.partner_.reserve(partner_.size());
  out.hist_.reserve(hist_.size());
  for (const std::int32_t o : order) {
    for (std::int32_t k = begin(o); k < end(o); ++k) out.add(partner_[k], hist_[k]);
    out.end_row();
  }
  *this = std::move(out);
}

void restore_history(const ContactRows& saved, const NeighborList& list, const ParticleStore& p,
                     std::vector<ContactHistory>& entries) {
  entries.assign(list.entry_count(), ContactHistory{});
  const std::size_t rows = std::min(saved.rows(), list.rows());
  for (std::size_t i = 0; i < rows; ++i) {
    std::int32_t s = saved.begin(i);
    const std::int32_t s_end = saved.end(i);
    for (std::int32_t k = list.offsets[i]; k < list.offsets[i + 1] && s < s_end; ++k) {
      const std::int64_t g = p.gid[list.neighbors[k]];
      while (s < s_end && saved.partner(s) < g) ++s; // partner left the list: history ends
      if (s < s_end && saved.partner(s) == g) entries[k] = saved.history(s++);
    }
  }
}

} // namespace pstac::dem
