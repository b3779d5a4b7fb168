#include "parallel/block_grid.hpp"

#include <algorithm>
#include <cmath>

namespace pstac::parallel {

void BlockGrid::setup(const dem::Domain& domain, double min_width, int max_blocks) {
  domain_ = domain;
  const Vec3 L = domain.length();
  const double len[3] = {L.x, L.y, L.z};
  double width = std::max(min_width, 1e-300);
  for (;;) {
    long total = 1;
    for (int a = 0; a < 3; ++a) {
      n_[a] = std::max(1, static_cast<int>(std::floor(len[a] / width)));
      total *= n_[a];
    }
    if (total <= max_blocks) break;
    width *= 1.1;
  }
  inv_width_ = {n_[0] / len[0], n_[1] / len[1], n_[2] / len[2]};

  adjacent_.assign(count(), {});
  for (int b = 0; b < count(); ++b) {
    const auto c = coords(b);
    auto& out = adjacent_[b];
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int d[3] = {dx, dy, dz};
          int w[3];
          std::array<int, 3> image{0, 0, 0};
          bool outside = false;
          for (int a = 0; a < 3; ++a) {
            const int u = c[a] + d[a];
            if (u >= 0 && u < n_[a]) {
              w[a] = u;
              continue;
            }
            if (!domain.periodic[a]) {
              outside = true;
              break;
            }
            w[a] = (u + n_[a]) % n_[a];
            image[a] = (u - w[a]) / n_[a];
          }
          if (outside) continue;
          const int nb = w[0] + n_[0] * (w[1] + n_[1] * w[2]);
          if (nb == b && image == std::array<int, 3>{0, 0, 0}) continue;
          const bool seen = std::any_of(out.begin(), out.end(), [&](const BlockNeighbor& o) {
            return o.block == nb && o.image == image;
          });
          if (!seen) out.push_back({nb, image});
        }
  }
}

double BlockGrid::min_width() const {
  const Vec3 L = domain_.length();
  return std::min({L.x / n_[0], L.y / n_[1], L.z / n_[2]});
}

int BlockGrid::block_of(const Vec3& x) const {
  const Vec3 r = x - domain_.lo;
  int i[3] = {static_cast<int>(std::floor(r.x * inv_width_.x)),
              static_cast<int>(std::floor(r.y * inv_width_.y)),
              static_cast<int>(std::floor(r.z * inv_width_.z))};
  for (int a = 0; a < 3; ++a) i[a] = std::clamp(i[a], 0, n_[a] - 1);
  return i[0] + n_[0] * (i[1] + n_[1] * i[2]);
}

double BlockGrid::distance2(int b, const Vec3& x) const {
  const auto c = coords(b);
  const double p[3] = {x.x - domain_.lo.x, x.y - domain_.lo.y, x.z - domain_.lo.z};
  const double inv[3] = {inv_width_.x, inv_width_.y, inv_width_.z};
  double d2 = 0.0;
  for (int a = 0; a < 3; ++a) {
    const double lo = c[a] / inv[a], hi = (c[a] + 1) / inv[a];
    const double d = p[a] < lo ? lo - p[a] : (p[a] > hi ? p[a] - hi : 0.0);
    d2 += d * d;
  }
  return d2;
}

std::array<int, 3> BlockGrid::coords(int b) const {
  return {b % n_[0], (b / n_[0]) % n_[1], b / (n_[0] * n_[1])};
}

} // namespace pstac::parallel
