// Packing particles into flat records of doubles for MPI: ghost copies (state only) and
// migrating particles (state, wall and pair contact history, contributors' per-particle state).
#pragma once

#include "dem/contact/contact_types.hpp"
#include "dem/contact_rows.hpp"
#include "dem/particles.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace pstac::dem {

// gid, x, v, w, force, torque, radius, mass, inertia, material, flags. The force and torque
// are those of the last evaluation: a restart continues with them instead of re-evaluating
// at the full-step velocity, which would change the next half-kick.
constexpr int kStateWords = 21;
constexpr int kHistoryWords = 9;
static_assert(sizeof(ContactHistory) == kHistoryWords * sizeof(double));

// Appends particle i's state, with its position moved by `shift` (a periodic image).
void pack_state(const ParticleStore& p, std::size_t i, const Vec3& shift, std::vector<double>& out);
// Appends the particle of record `in` to p; returns the words read.
std::size_t unpack_state(const double* in, ParticleStore& p);

void pack_history(const ContactHistory& h, std::vector<double>& out);
ContactHistory unpack_history(const double* in);

// A migrating particle: state, then `walls` wall histories, then its contact row, then one
// length-prefixed block per contributor (`extra`, possibly empty).
void pack_migrant(const ParticleStore& p, std::size_t i, std::span<const ContactHistory> walls,
                  std::span<const std::int64_t> partners, std::span<const ContactHistory> row,
                  const std::vector<std::vector<double>>& extra, std::vector<double>& out);
// Appends to p, wall_history and rows; calls extra(c, words) for each contributor block.
template <class Extra>
std::size_t unpack_migrant(const double* in, std::size_t walls, ParticleStore& p,
                           std::vector<ContactHistory>& wall_history, ContactRows& rows,
                           std::size_t contributors, Extra&& extra) {
  std::size_t q = unpack_state(in, p);
  for (std::size_t w = 0; w < walls; ++w, q += kHistoryWords)
    wall_history.push_back(unpack_history(in + q));
  const auto n = static_cast<std::size_t>(in[q++]);
  for (std::size_t k = 0; k < n; ++k, q += 1 + kHistoryWords)
    rows.add(static_cast<std::int64_t>(in[q]), unpack_history(in + q + 1));
  rows.end_row();
  for (std::size_t c = 0; c < contributors; ++c) {
    const auto len = static_cast<std::size_t>(in[q++]);
    extra(c, p.gid.back(), std::span<const double>(in + q, len));
    q += len;
  }
  return q;
}

} // namespace pstac::dem
