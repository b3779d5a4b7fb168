#include "dem/bonds.hpp"

#include "dem/contact/linear_normal.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <tuple>

namespace pstac::dem {

namespace {

// lo, hi, length0, stiffness, strength, damping, shear xyz, twist, bend xyz
constexpr std::size_t kWords = 13;

bool key_less(const Bond& a, const Bond& b) {
  return std::tie(a.lo, a.hi) < std::tie(b.lo, b.hi);
}

// gid -> slot of every copy in p, the owned copy first: a periodic image of an owned particle
// must not take its place.
std::unordered_map<std::int64_t, std::int32_t> slots_by_gid(const ParticleStore& p) {
  std::unordered_map<std::int64_t, std::int32_t> at;
  at.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    if (!(p.flags[i] & kGhost)) at.emplace(p.gid[i], static_cast<std::int32_t>(i));
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.flags[i] & kGhost) at.emplace(p.gid[i], static_cast<std::int32_t>(i));
  return at;
}

} // namespace

BondSet::BondSet(Domain domain, MaterialTable materials, BondParams params)
    : domain_(domain), materials_(std::move(materials)), params_(params) {}

BondSet::BondSet(Domain domain, MaterialTable materials, BondParams params,
                 ParallelBondParams parallel)
    : domain_(domain), materials_(std::move(materials)), params_(params), parallel_(true),
      pb_(parallel) {}

void BondSet::index(const ParticleStore& p) {
  slot_ = slots_by_gid(p);
  owned_flag_.assign(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) owned_flag_[i] = !(p.flags[i] & kGhost);
  indexed_size_ = p.size();
  ends_valid_ = false;
}

void BondSet::sort_unique() {
  ends_valid_ = false;
  // Bonds that arrived (migration, a checkpoint read or written) join; where this rank holds
  // the bond already, the copies are equal and one is kept.
  bonds_.insert(bonds_.end(), incoming_.begin(), incoming_.end());
  incoming_.clear();
  std::stable_sort(bonds_.begin(), bonds_.end(), key_less);
  bonds_.erase(
      std::unique(bonds_.begin(), bonds_.end(),
                  [](const Bond& a, const Bond& b) { return a.lo == b.lo && a.hi == b.hi; }),
      bonds_.end());
}

long BondSet::bond(const ParticleStore& p, double distance_ratio) {
  if (!(distance_ratio >= 1.0))
    throw std::invalid_argument("bond distance ratio " + std::to_string(distance_ratio) +
                                " is below contact (>= 1 needed)");
  index(p);
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  // A cell grid over every copy (owned and ghost) with cells at least one bonding reach wide.
  // A ghost holds its owner's position bits (its periodic image is not applied), so along a
  // periodic axis the cells wrap: n cells over the period, neighbours taken modulo n.
  const double reach_max = std::max(2.0 * r_max * distance_ratio, 1e-300);
  const Vec3 L = domain_.length();
  const double lo_a[3] = {domain_.lo.x, domain_.lo.y, domain_.lo.z};
  const double len[3] = {L.x, L.y, L.z};
  long ncell[3] = {0, 0, 0}; // 0: not periodic
  double width[3];
  for (int a = 0; a < 3; ++a) {
    width[a] = reach_max;
    if (domain_.periodic[a]) {
      ncell[a] = std::max(1L, static_cast<long>(std::floor(len[a] / reach_max)));
      width[a] = len[a] / static_cast<double>(ncell[a]);
    }
  }
  auto cell_of = [&](const Vec3& x, int a) {
    const double c = a == 0 ? x.x : (a == 1 ? x.y : x.z);
    const long k = static_cast<long>(std::floor((c - lo_a[a]) / width[a]));
    return ncell[a] ? ((k % ncell[a]) + ncell[a]) % ncell[a] : k;
  };
  using Key = std::tuple<long, long, long>;
  struct Hash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(std::get<0>(k) * 73856093L ^ std::get<1>(k) * 19349663L ^
                                      std::get<2>(k) * 83492791L);
    }
  };
  std::unordered_map<Key, std::vector<std::int32_t>, Hash> grid;
  for (std::size_t i = 0; i < p.size(); ++i)
    grid[{cell_of(p.x[i], 0), cell_of(p.x[i], 1), cell_of(p.x[i], 2)}].push_back(
        static_cast<std::int32_t>(i));
  // The cells to visit along an axis: the three around k, wrapped and without repeats.
  auto around = [&](long k, int a) {
    std::vector<long> out;
    for (long d = -1; d <= 1; ++d) {
      const long c = ncell[a] ? ((k + d) % ncell[a] + ncell[a]) % ncell[a] : k + d;
      if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
    }
    return out;
  };
  const std::size_t before = bonds_.size();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!owned_flag_[i]) continue;
    const std::vector<long> ca = around(cell_of(p.x[i], 0), 0), cb = around(cell_of(p.x[i], 1), 1),
                            cc = around(cell_of(p.x[i], 2), 2);
    for (const long a : ca)
      for (const long b : cb)
        for (const long c : cc) {
          const auto it = grid.find({a, b, c});
          if (it == grid.end()) continue;
          for (const std::int32_t j : it->second) {
            if (p.gid[j] == p.gid[i] || (owned_flag_[j] && p.gid[j] < p.gid[i])) continue;
            const bool i_lo = p.gid[i] < p.gid[j];
            const std::size_t lo = i_lo ? i : j, hi = i_lo ? j : i;
            // The stored positions are the owners' bits; the minimum image gives the same
            // separation on every rank.
            const double d = norm(domain_.displacement(p.x[lo], p.x[hi]));
            const double reach = distance_ratio * (p.radius[lo] + p.radius[hi]);
            if (d > reach) continue;
            const PairParams& pp = materials_.pair(p.material[lo], p.material[hi]);
            const double m_eq = equivalent_mass(p.mass[lo], p.mass[hi]);
            const double phi = pair_diameter(p.radius[lo], p.radius[hi]);
            Bond bnd;
            bnd.lo = p.gid[lo];
            bnd.hi = p.gid[hi];
            BondState& s = bnd.state;
            s.length0 = d;
            if (parallel_) {
              s.stiffness = parallel_bond_stiffness(pb_, p.radius[lo], p.radius[hi]);
            } else {
              s.stiffness =
                  bond_stiffness(params_.stiffness_factor, linear_stiffness(pp, m_eq, phi));
              s.strength = bond_strength(phi, d,
                                         bond_max_strength(params_.strength_factor, s.stiffness,
                                                           pp.delta_max_ratio * phi));
            }
            s.damping = 2.0 * params_.damping_ratio * std::sqrt(s.stiffness * m_eq);
            bonds_.push_back(bnd);
          }
        }
  }
  sort_unique();
  return static_cast<long>(bonds_.size()) - static_cast<long>(before);
}

void BondSet::on_rebuild(const ParticleStore& p) {
  index(p);
  sort_unique(); // with the bonds that arrived with migrants
  // Keep only the bonds with an owned end here and both ends still in the run: a partner
  // within bonding reach is always within the ghost layer, so one not found anywhere has left
  // the domain (lost), and its bonds go with it.
  bonds_.erase(std::remove_if(bonds_.begin(), bonds_.end(),
                              [&](const Bond& b) {
                                const auto a = slot_.find(b.lo), c = slot_.find(b.hi);
                                if (a == slot_.end() || c == slot_.end()) return true;
                                return !owned_flag_[a->second] && !owned_flag_[c->second];
                              }),
               bonds_.end());
  // The break counts of a lost particle pass to this rank's lowest-gid owned particle, so the
  // totals stay (and travel in checkpoints); with no owned particle here they stay on the rank.
  std::int64_t carrier = -1;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (owned_flag_[i] && (carrier < 0 || p.gid[i] < carrier)) carrier = p.gid[i];
  std::array<long, 2> orphaned{0, 0};
  for (auto it = broken_of_.begin(); it != broken_of_.end();)
    if (!slot_.count(it->first)) {
      orphaned[0] += it->second[0];
      orphaned[1] += it->second[1];
      it = broken_of_.erase(it);
    } else {
      ++it;
    }
  if (orphaned[0] || orphaned[1]) {
    auto& n = carrier >= 0 ? broken_of_[carrier] : broken_orphan_;
    n[0] += orphaned[0];
    n[1] += orphaned[1];
  }
}

// Each bond's two slots, found once per change of the store or of the bond list rather than
// twice a bond every step.
void BondSet::resolve_ends(const ParticleStore& p) {
  ends_.resize(bonds_.size());
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    const Bond& b = bonds_[k];
    const auto a = slot_.find(b.lo), c = slot_.find(b.hi);
    if (a == slot_.end() || c == slot_.end()) {
      const auto& known = a == slot_.end() ? c : a;
      throw std::runtime_error(
          "bond " + std::to_string(b.lo) + "-" + std::to_string(b.hi) + ": particle " +
          std::to_string(a == slot_.end() ? b.lo : b.hi) + " is beyond this rank's ghosts (its " +
          "partner, " + (owned_flag_[known->second] ? "owned" : "a ghost") + " here, at " +
          std::to_string(p.x[known->second].x) + ", " + std::to_string(p.x[known->second].y) +
          ", " + std::to_string(p.x[known->second].z) + ")");
    }
    ends_[k] = {a->second, c->second};
  }
  ends_valid_ = true;
}

void BondSet::add_forces(ParticleStore& p, const std::vector<std::int32_t>& /*owned*/, double dt) {
  if (p.size() != indexed_size_) index(p);
  if (!incoming_.empty()) sort_unique(); // e.g. put back after a checkpoint was written
  if (!ends_valid_) resolve_ends(p);
  std::size_t kept = 0; // broken bonds are dropped as the loop goes, keeping the order
  for (std::size_t k = 0; k < bonds_.size(); ++k) {
    Bond& b = bonds_[k];
    const auto [i, j] = ends_[k];
    const BondEnds e{domain_.displacement(p.x[i], p.x[j]),
                     p.v[i] - p.v[j],
                     p.w[i],
                     p.w[j],
                     p.radius[i],
                     p.radius[j]};
    const BondForce f =
        parallel_ ? parallel_bond_force(b.state, pb_, e, dt) : bond_force(b.state, e, dt);
    if (f.broken) {
      if (owned_flag_[i]) {
        ++broken_of_[b.lo][f.by_tension ? 0 : 1];
        const double a = p.radius[i] / (p.radius[i] + p.radius[j]);
        breaks_.push_back({p.x[i] - domain_.displacement(p.x[i], p.x[j]) * a, now_, f.by_tension});
      }
      continue;
    }
    if (owned_flag_[i]) {
      p.f[i] += f.force;
      p.t[i] += f.torque_i;
    }
    if (owned_flag_[j]) {
      p.f[j] -= f.force;
      p.t[j] += f.torque_j;
    }
    if (kept != k) {
      bonds_[kept] = b;
      ends_[kept] = ends_[k];
    }
    ++kept;
  }
  bonds_.resize(kept);
  ends_.resize(kept);
}

std::unordered_set<std::int64_t> BondSet::bonded_grains() const {
  std::unordered_set<std::int64_t> out;
  for (const Bond& b : bonds_) out.insert({b.lo, b.hi});
  for (const Bond& b : incoming_) out.insert({b.lo, b.hi});
  return out;
}

void BondSet::segments(const ParticleStore& p, std::vector<double>& xyz) {
  if (!incoming_.empty()) sort_unique();
  // By gid in `p` itself (not slot_): p may be a device backend's download, in its own order.
  const auto at = slots_by_gid(p);
  for (const Bond& b : bonds_) {
    const auto a = at.find(b.lo), c = at.find(b.hi);
    if (a == at.end() || c == at.end() || (p.flags[a->second] & kGhost)) continue;
    const Vec3& xa = p.x[a->second];
    const Vec3 xb = xa - domain_.displacement(xa, p.x[c->second]);
    xyz.insert(xyz.end(), {xa.x, xa.y, xa.z, xb.x, xb.y, xb.z});
  }
}

void BondSet::adopt(std::vector<Bond> intact,
                    const std::vector<std::pair<std::int64_t, BondBreak>>& broken) {
  bonds_ = std::move(intact);
  incoming_.clear();
  ends_valid_ = false;
  for (const auto& [lo, brk] : broken) {
    ++broken_of_[lo][brk.tension ? 0 : 1];
    breaks_.push_back(brk);
  }
}

void BondSet::reduce(MPI_Comm comm) {
  if (!incoming_.empty()) sort_unique();
  long v[3] = {0, 0, 0};
  auto owned_here = [&](std::int64_t gid) {
    const auto a = slot_.find(gid);
    return a != slot_.end() && owned_flag_[a->second];
  };
  for (const Bond& b : bonds_) v[0] += owned_here(b.lo);
  for (const auto& [gid, n] : broken_of_)
    if (owned_here(gid)) {
      v[1] += n[0];
      v[2] += n[1];
    }
  v[1] += broken_orphan_[0];
  v[2] += broken_orphan_[1];
  MPI_Allreduce(MPI_IN_PLACE, v, 3, MPI_LONG, MPI_SUM, comm);
  counts_ = {v[0], v[1], v[2]};
}

// A particle's words: its break counts as a bond's lower end (tension, shear), then its bonds,
// kWords each.
void BondSet::take_particle_state(const std::unordered_set<std::int64_t>& leaving,
                                  std::unordered_map<std::int64_t, std::vector<double>>& out) {
  if (!incoming_.empty()) sort_unique(); // bonds put here since (a restart) leave too
  auto words_of = [&](std::int64_t g) -> std::vector<double>& {
    auto [it, fresh] = out.try_emplace(g);
    if (fresh) {
      const auto c = broken_of_.find(g);
      it->second = {c == broken_of_.end() ? 0.0 : static_cast<double>(c->second[0]),
                    c == broken_of_.end() ? 0.0 : static_cast<double>(c->second[1])};
    }
    return it->second;
  };
  // The bonds go with the particle; this rank's copy stays until on_rebuild() finds no owned
  // end for it here. The counts go (and come back if the particle stays: a checkpoint).
  for (const Bond& b : bonds_)
    for (const std::int64_t g : {b.lo, b.hi})
      if (leaving.count(g)) {
        const BondState& s = b.state;
        words_of(g).insert(words_of(g).end(),
                           {static_cast<double>(b.lo), static_cast<double>(b.hi), s.length0,
                            s.stiffness, s.strength, s.damping, s.shear.x, s.shear.y, s.shear.z,
                            s.twist, s.bend.x, s.bend.y, s.bend.z});
      }
  for (auto it = broken_of_.begin(); it != broken_of_.end();)
    if (leaving.count(it->first)) {
      words_of(it->first);
      it = broken_of_.erase(it);
    } else {
      ++it;
    }
}

void BondSet::put_particle_state(std::int64_t gid, std::span<const double> words) {
  if (words.empty()) return; // a grain with no bonds and no breaks (a file's empty block)
  if (words.size() < 2 || (words.size() - 2) % kWords != 0)
    throw std::runtime_error("bond state of particle " + std::to_string(gid) + ": " +
                             std::to_string(words.size()) + " words do not make whole records");
  if (words[0] != 0.0 || words[1] != 0.0) {
    auto& n = broken_of_[gid];
    n[0] += static_cast<long>(words[0]);
    n[1] += static_cast<long>(words[1]);
  }
  for (std::size_t k = 2; k + kWords <= words.size(); k += kWords) {
    Bond b;
    b.lo = static_cast<std::int64_t>(words[k]);
    b.hi = static_cast<std::int64_t>(words[k + 1]);
    BondState& s = b.state;
    s.length0 = words[k + 2];
    s.stiffness = words[k + 3];
    s.strength = words[k + 4];
    s.damping = words[k + 5];
    s.shear = {words[k + 6], words[k + 7], words[k + 8]};
    s.twist = words[k + 9];
    s.bend = {words[k + 10], words[k + 11], words[k + 12]};
    incoming_.push_back(b); // merged before the next use (a copy may already be here)
  }
}

} // namespace pstac::dem
