#include "dem/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace pstac::dem {

namespace {

// Spatial hash of spheres near the region, to test new spheres for overlap quickly.
class OverlapIndex {
public:
  OverlapIndex(const Region& region, double cell) : lo_(region.lo), inv_(1.0 / cell) {}

  void add(const Vec3& x, double r) {
    spheres_.push_back({x, r});
    cells_[key(x)].push_back(static_cast<int>(spheres_.size() - 1));
    r_largest_ = std::max(r_largest_, r);
  }

  // rmax: the largest radius the spec inserts; spheres already present (other inserters)
  // may be larger, so the search reaches as far as the largest sphere indexed.
  bool overlaps(const Vec3& x, double r, double rmax) const {
    const auto [cx, cy, cz] = coords(x);
    const int reach = static_cast<int>(std::ceil((r + std::max(rmax, r_largest_)) * inv_));
    for (int dz = -reach; dz <= reach; ++dz)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dx = -reach; dx <= reach; ++dx) {
          auto it = cells_.find(pack(cx + dx, cy + dy, cz + dz));
          if (it == cells_.end()) continue;
          for (int s : it->second) {
            const double cut = r + spheres_[s].r;
            if (norm2(spheres_[s].x - x) < cut * cut) return true;
          }
        }
    return false;
  }

private:
  struct Sphere {
    Vec3 x;
    double r;
  };
  std::tuple<long, long, long> coords(const Vec3& x) const {
    const Vec3 q = (x - lo_) * inv_;
    return {static_cast<long>(std::floor(q.x)), static_cast<long>(std::floor(q.y)),
            static_cast<long>(std::floor(q.z))};
  }
  static long long pack(long x, long y, long z) {
    return ((x + (1 << 20)) << 42) ^ ((y + (1 << 20)) << 21) ^ (z + (1 << 20));
  }
  long long key(const Vec3& x) const {
    const auto [a, b, c] = coords(x);
    return pack(a, b, c);
  }

  Vec3 lo_;
  double inv_;
  double r_largest_ = 0.0;
  std::vector<Sphere> spheres_;
  std::unordered_map<long long, std::vector<int>> cells_;
};

} // namespace

Inserter::Inserter(InsertSpec spec)
    : spec_(std::move(spec)), rng_(spec_.seed), next_batch_(spec_.start) {}

Inserter::State Inserter::state() const {
  std::ostringstream rng;
  rng << rng_;
  return {inserted_, shortfall_, requested_, done_, next_batch_, rng.str()};
}

void Inserter::set_state(const State& s) {
  inserted_ = s.inserted;
  shortfall_ = s.shortfall;
  requested_ = s.requested;
  done_ = s.done;
  next_batch_ = s.next_batch;
  std::istringstream rng(s.rng);
  rng >> rng_;
}

bool Inserter::due(double t) const {
  if (done_ || t + 1e-15 < spec_.start) return false;
  return spec_.mode != InsertSpec::Mode::Pour || t + 1e-15 >= next_batch_;
}

std::size_t Inserter::insert_due(double t, ParticleStore& p, std::int64_t& next_gid) {
  if (done_ || t + 1e-15 < spec_.start) return 0;
  switch (spec_.mode) {
  case InsertSpec::Mode::Lattice:
    done_ = true;
    return fill_lattice(p, next_gid);
  case InsertSpec::Mode::Random: {
    done_ = true;
    long wanted = spec_.count;
    if (spec_.fraction > 0.0) {
      // Expected particle volume from the distribution's mean cube (sampled).
      std::mt19937_64 probe(spec_.seed ^ 0x9e3779b97f4a7c15ULL);
      double mean_vol = 0.0;
      for (int k = 0; k < 1000; ++k) {
        const double d = spec_.sizes.sample(probe);
        mean_vol += d * d * d * M_PI / 6.0 / 1000.0;
      }
      const long by_fraction = static_cast<long>(spec_.fraction * spec_.region.volume() / mean_vol);
      wanted = wanted > 0 ? std::min(wanted, by_fraction) : by_fraction;
    }
    requested_ = wanted;
    return place_random(wanted, p, next_gid);
  }
  case InsertSpec::Mode::Pour: {
    // Batches, not single particles per step: every insertion forces a neighbour rebuild.
    if (t + 1e-15 < next_batch_) return 0;
    next_batch_ += spec_.interval;
    const long due = std::min<long>(
        spec_.count, static_cast<long>(std::floor((t - spec_.start) * spec_.rate + 1.0)));
    const long wanted = due - inserted_;
    requested_ = spec_.count;
    shortfall_ = 0;
    const std::size_t got = wanted > 0 ? place_random(wanted, p, next_gid) : 0;
    if (inserted_ >= spec_.count) done_ = true;
    return got;
  }
  }
  return 0;
}

std::size_t Inserter::fill_lattice(ParticleStore& p, std::int64_t& next_gid) {
  // Hexagonal close packing of spheres of the largest diameter: layers A-B-A-B.
  const double d = spec_.sizes.max_diameter() * (1.0 + spec_.gap);
  const double r = 0.5 * d;
  const Region& g = spec_.region;
  const double dy = d * std::sqrt(3.0) / 2.0;
  const double dz = d * std::sqrt(2.0 / 3.0);
  std::size_t added = 0;
  for (int k = 0;; ++k) {
    const double z = g.lo.z + r + k * dz;
    if (z + r > g.hi.z + 1e-12 * d) break;
    const double shift_x = (k % 2) ? 0.5 * d : 0.0;
    const double shift_y = (k % 2) ? dy / 3.0 : 0.0;
    for (int j = 0;; ++j) {
      const double y = g.lo.y + r + shift_y + j * dy;
      if (y + r > g.hi.y + 1e-12 * d) break;
      const double off = (j % 2) ? 0.5 * d : 0.0;
      for (int i = 0;; ++i) {
        const double x = g.lo.x + r + std::fmod(off + shift_x, d) + i * d;
        if (x + r > g.hi.x + 1e-12 * d) break;
        const Vec3 pos{x, y, z};
        if (!g.holds(pos, r * (1.0 - 1e-9))) continue;
        if (spec_.count > 0 && inserted_ >= spec_.count) return added;
        const double radius = 0.5 * spec_.sizes.sample(rng_);
        const std::size_t idx =
            p.add(next_gid++, pos, radius, spec_.density, spec_.material, spec_.flags);
        p.v[idx] = spec_.velocity;
        ++inserted_;
        ++added;
      }
    }
  }
  return added;
}

std::size_t Inserter::place_random(long wanted, ParticleStore& p, std::int64_t& next_gid) {
  const double rmax = 0.5 * spec_.sizes.max_diameter();
  OverlapIndex index(spec_.region, 2.0 * rmax);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.x[i];
    const Region& g = spec_.region;
    if (x.x + p.radius[i] >= g.lo.x && x.x - p.radius[i] <= g.hi.x && x.y + p.radius[i] >= g.lo.y &&
        x.y - p.radius[i] <= g.hi.y && x.z + p.radius[i] >= g.lo.z && x.z - p.radius[i] <= g.hi.z)
      index.add(x, p.radius[i]);
  }
  std::size_t added = 0;
  const int attempts_per_particle = 200;
  for (long n = 0; n < wanted; ++n) {
    const double radius = 0.5 * spec_.sizes.sample(rng_);
    bool placed = false;
    for (int a = 0; a < attempts_per_particle && !placed; ++a) {
      const Vec3 x = spec_.region.random_centre(radius, rng_);
      if (!spec_.region.holds(x, radius) || index.overlaps(x, radius, rmax)) continue;
      const std::size_t idx =
          p.add(next_gid++, x, radius, spec_.density, spec_.material, spec_.flags);
      p.v[idx] = spec_.velocity;
      index.add(x, radius);
      placed = true;
    }
    if (!placed) {
      // The region is full for now; a pour retries the rest on later steps.
      shortfall_ = wanted - n;
      break;
    }
    ++inserted_;
    ++added;
  }
  return added;
}

} // namespace pstac::dem
