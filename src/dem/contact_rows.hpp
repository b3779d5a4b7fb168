// Contact history of owned particles' neighbour rows, keyed by the partner's global id, so it
// survives re-sorting, migration to another rank and the rebuild of the neighbour list.
#pragma once

#include "dem/contact/contact_types.hpp"
#include "dem/neighbor_list.hpp"
#include "dem/particles.hpp"

#include <cstdint>
#include <vector>

namespace pstac::dem {

// One row per owned particle: the (partner gid, history) pairs that are not at rest
// (an all-zero history is the same as no contact), ascending by partner gid.
class ContactRows {
public:
  void clear();
  void add(std::int64_t partner, const ContactHistory& h) {
    partner_.push_back(partner);
    hist_.push_back(h);
  }
  void end_row() { offsets_.push_back(static_cast<std::int32_t>(partner_.size())); }
  std::size_t rows() const { return offsets_.size() - 1; }
  std::int32_t begin(std::size_t row) const { return offsets_[row]; }
  std::int32_t end(std::size_t row) const { return offsets_[row + 1]; }
  std::int64_t partner(std::int32_t k) const { return partner_[k]; }
  const ContactHistory& history(std::int32_t k) const { return hist_[k]; }
  // New row k is old row order[k].
  void permute(const std::vector<std::int32_t>& order);

private:
  std::vector<std::int32_t> offsets_{0};
  std::vector<std::int64_t> partner_;
  std::vector<ContactHistory> hist_;
};

// Whether a spring is all zero (nothing to keep).
inline bool at_rest(const ContactHistory& h) {
  return h.tangential.x == 0.0 && h.tangential.y == 0.0 && h.tangential.z == 0.0 &&
         h.rolling.x == 0.0 && h.rolling.y == 0.0 && h.rolling.z == 0.0 && h.microslip.x == 0.0 &&
         h.microslip.y == 0.0 && h.microslip.z == 0.0;
}

// entries[k] for every list entry: the saved history of that (row, partner gid), else zero.
// Row i of `saved` belongs to particle i of the list; both rows ascend by gid (a merge).
void restore_history(const ContactRows& saved, const NeighborList& list, const ParticleStore& p,
                     std::vector<ContactHistory>& entries);

} // namespace pstac::dem
