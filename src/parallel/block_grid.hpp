// BlockGrid: the domain cut into boxes ("blocks"), the unit of ownership for particles (and,
// later, fluid cells) that the partitioner distributes over ranks.
#pragma once

#include "dem/domain.hpp"

#include <array>
#include <vector>

namespace pstac::parallel {

// A block's neighbour across one of the 26 directions, and the periodic image it is seen
// through: block `block` holds particles that block b's owner sees at x - image * L.
struct BlockNeighbor {
  int block;
  std::array<int, 3> image; // -1, 0 or +1 box lengths per axis
};

class BlockGrid {
public:
  // Blocks at least `min_width` wide (the neighbour cut-off, so that every neighbour of a
  // particle lies in an adjacent block), and wider when there would be more than
  // `max_blocks`, which keeps the partitioner's graph small.
  void setup(const dem::Domain& domain, double min_width, int max_blocks = 4096);

  int dims(int axis) const { return n_[axis]; }
  int count() const { return n_[0] * n_[1] * n_[2]; }
  double min_width() const;
  // Block of a position already wrapped into the domain (clamped at non-periodic sides).
  int block_of(const Vec3& x) const;
  std::array<int, 3> coords(int b) const;
  // Squared distance from x to block b's box (0 inside it).
  double distance2(int b, const Vec3& x) const;
  // The distinct (block, image) pairs around b, b itself under a non-zero image included
  // (a periodic axis one or two blocks long), b under image 0 excluded.
  const std::vector<BlockNeighbor>& neighbors(int b) const { return adjacent_[b]; }
  const dem::Domain& domain() const { return domain_; }

private:
  dem::Domain domain_;
  int n_[3] = {1, 1, 1};
  Vec3 inv_width_;
  std::vector<std::vector<BlockNeighbor>> adjacent_;
};

} // namespace pstac::parallel
