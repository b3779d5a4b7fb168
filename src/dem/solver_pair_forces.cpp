// Solver: the particle-particle force loop, one contact evaluation per pair and a particle's
// force independent of the rank count.
#include "core/error.hpp"
#include "dem/contact/contact_law.hpp"
#include "dem/contact_rows.hpp"
#include "dem/solver.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace pstac::dem {

// A row of particle i ascends by partner gid: [offsets, split) are its lower-gid partners,
// [split, end) its higher-gid ones. A pair is evaluated once, seen from its lower-gid side
// (entries of `eval`): the lower side's share is added into a sum of the row's higher part
// at once; the higher side's share is written into its own row entry (its low part), which
// pass 2 sums in gid order. A particle's force is then (sum of its low part, in gid order)
// + (sum of its high part, in gid order): this depends on the partner set and the gids
// alone, never on which partners are ghosts, so not on the rank count. A pair with a ghost
// is evaluated on both ranks, by the same formula on the same bits: the separation is
// (x_lo - x_hi) + (image_lo - image_hi) with every position its owner's bits.
template <bool History> void Solver::pair_forces() {
  auto& P = particles;
  const int nm = materials_.count();
  const double dt = settings_.dt;
  const std::size_t n = owned_.size();
  const std::size_t entries = list_.neighbors.size();
  low_share_.resize(entries);
  // Only the low-part entries that are contacts now are written; their flags tell pass 2.
  low_touching_.assign(entries, 0);
  low_contacts_.assign(n, 0);
  // Raw pointers: the flag stores (bytes) would otherwise make the compiler reload every
  // vector's data pointer after each store.
  const std::int32_t* const nb = list_.neighbors.data();
  const std::int32_t* const rev = list_.reverse.data();
  const std::int32_t* const eval = list_.eval.data();
  const std::int32_t* const eval_offsets = list_.eval_offsets.data();
  const std::int32_t* const split = list_.split.data();
  const Vec3* const x = P.x.data();
  const Vec3* const v = P.v.data();
  const Vec3* const w = P.w.data();
  const double* const radius = P.radius.data();
  const double* const mass = P.mass.data();
  const std::uint32_t* const flags = P.flags.data();
  const std::int32_t* const material = P.material.data();
  const Vec3* const image = image_.data();
  const PairParams* const pairs = materials_.pairs.data();
  ContactHistory* const history = pair_history_.data();
  LowShare* const low_share = low_share_.data();
  std::uint8_t* const low_touching = low_touching_.data();
  std::int32_t* const low_contacts = low_contacts_.data();
  Vec3* const f = P.f.data();
  Vec3* const t = P.t.data();
  if constexpr (History) {
    if (!springs_known_) {
      spring_set_.resize(entries);
      for (std::size_t k = 0; k < entries; ++k) spring_set_[k] = !at_rest(pair_history_[k]);
      springs_known_ = true;
    }
  }
  std::uint8_t* const spring_set = spring_set_.data();
  // The higher-gid row's copy of an owned pair's spring is brought up to date only when the
  // rows are read (sync_springs): writing it here each step would cost a second scattered
  // store per contact.
  if constexpr (History) springs_synced_ = false;
  ContactHistory scratch;
  // Rows go in blocks: a branch-free distance test over a block's candidates collects its
  // contacts, then the contacts are evaluated one after another. The evaluations are
  // independent (long chains of divisions and roots), so the processor overlaps them, which
  // it cannot across unpredictable touching tests (a dense bed's row has ~2 candidates of
  // which ~0.4 touch).
  constexpr std::size_t kBlockRows = 64;
  batch_.resize(kBlockRows * static_cast<std::size_t>(list_.max_eval_row()));
  BatchEntry* const batch = batch_.data();
  for (std::size_t i0 = 0; i0 < n; i0 += kBlockRows) {
    const std::size_t i1 = std::min(n, i0 + kBlockRows);
    std::size_t count = 0;
    for (std::size_t i = i0; i < i1; ++i)
      for (std::int32_t e = eval_offsets[i]; e < eval_offsets[i + 1]; ++e) {
        const std::int32_t k = eval[e];
        const std::int32_t j = nb[k];
        const bool i_low = k >= split[i];
        const std::size_t lo = i_low ? i : j, hi = i_low ? j : i;
        // (x_lo - x_hi) + (image_lo - image_hi); i is owned (image 0), so only a ghost j
        // adds its image: the same value on every rank count (an owned pair's +0 changes
        // nothing).
        Vec3 dx = x[lo] - x[hi];
        if (static_cast<std::size_t>(j) >= n) dx += i_low ? -image[j] : image[j];
        const double rs = radius[lo] + radius[hi];
        const bool apart = norm2(dx) >= rs * rs;
        const bool fixed = (flags[lo] & kFixed) && (flags[hi] & kFixed);
        batch[count] = {k, static_cast<std::int32_t>(i)};
        count += !(apart || fixed);
        if constexpr (History) {
          if (apart && spring_set[k]) { // the contact has ended: its spring goes
            history[k] = {};
            spring_set[k] = 0;
          }
        }
      }
    for (std::size_t m = 0; m < count; ++m) {
      const std::int32_t k = batch[m].entry;
      const std::size_t i = static_cast<std::size_t>(batch[m].row);
      const std::int32_t j = nb[k];
      const bool i_low = k >= split[i];
      const std::size_t lo = i_low ? i : j, hi = i_low ? j : i;
      const std::int32_t k_hi = i_low ? rev[k] : -1; // hi's entry when hi is owned here
      Vec3 dx = x[lo] - x[hi];
      if (static_cast<std::size_t>(j) >= n) dx += i_low ? -image[j] : image[j];
      const PairParams& pp = pairs[material[lo] * nm + material[hi]];
      if (!pp.defined) throw_undefined_pair(material[lo], material[hi]);
      const double dist = std::sqrt(norm2(dx));
      const ContactInput c = sphere_sphere_contact(dx, dist, radius[lo], radius[hi], mass[lo],
                                                   mass[hi], v[lo], v[hi], w[lo], w[hi], dt);
      // Without history laws the per-pair state is never read: use a scratch copy.
      ContactHistory& h = History ? history[k] : (scratch = {});
      const ContactOutput out = contact_force(pp, c, h);
      if constexpr (History) spring_set[k] = 1;
      const double a_lo = radius[lo] - 0.5 * c.overlap;
      const double a_hi = radius[hi] - 0.5 * c.overlap;
      const Vec3 f_hi = -out.force;
      // Equal levers (equal radii) need no ratio: x * 1 would give the same bits anyway.
      const Vec3 t_hi = (a_hi == a_lo ? out.torque_t : out.torque_t * (a_hi / a_lo)) - out.torque_r;
      if (i_low) {
        // The high part's sum, in gid order (f and t are zero before the first term).
        f[i] += out.force;
        t[i] += out.torque_t + out.torque_r;
        if (k_hi >= 0) {
          low_touching[k_hi] = 1;
          ++low_contacts[j];
          low_share[k_hi] = {f_hi, t_hi};
        }
      } else {
        low_touching[k] = 1;
        ++low_contacts[i];
        low_share[k] = {f_hi, t_hi};
      }
    }
  }
  add_low_shares();
}

void Solver::add_low_shares() {
  // Pass 2: a row's low part in gid order, then its high part's sum (already in f and t).
  const std::int32_t* const offsets = list_.offsets.data();
  const std::int32_t* const split = list_.split.data();
  const std::uint8_t* const low_touching = low_touching_.data();
  const LowShare* const low_share = low_share_.data();
  Vec3* const f = particles.f.data();
  Vec3* const t = particles.t.data();
  for (std::size_t i = 0; i < owned_.size(); ++i) {
    if (low_contacts_[i] == 0) continue; // no lower-gid partner touches
    Vec3 f_low{}, t_low{};
    for (std::int32_t k = offsets[i]; k < split[i]; ++k) {
      if (!low_touching[k]) continue;
      f_low += low_share[k].force;
      t_low += low_share[k].torque;
    }
    f[i] = f_low + f[i];
    t[i] = t_low + t[i];
  }
}

template void Solver::pair_forces<true>();
template void Solver::pair_forces<false>();

void Solver::throw_undefined_pair(int a, int b) const {
  const std::string& na = materials_.materials[a].name;
  const std::string& nb = materials_.materials[b].name;
  throw InputError("materials '" + na + "' and '" + nb + "' touch but no [contact." + na + "." +
                   nb + "] section is given");
}

} // namespace pstac::dem
