#include "dem/solver.hpp"

#include "core/error.hpp"
#include "dem/contact/contact_law.hpp"
#include "dem/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace pstac::dem {

bool Solver::inserting() const {
  for (const Inserter& ins : inserters_)
    if (!ins.finished()) return true;
  return false;
}

long Solver::steps_before_insertion(long limit) const {
  if (!inserting()) return limit;
  double t = time;
  for (long k = 0; k < limit; ++k) {
    t += settings_.dt; // as advance_clock()
    for (const Inserter& ins : inserters_)
      if (ins.due(t)) return k;
  }
  return limit;
}

void Solver::compute_forces() {
  for (const std::int32_t i : owned_) {
    particles.f[i] = {};
    particles.t[i] = {};
  }
  // Specialised at compile time on whether any pair law keeps contact history.
  need_history_ ? pair_forces<true>() : pair_forces<false>();
  wall_forces_on_owned();
  for (auto& c : contributors_) c->add_forces(particles, owned_, settings_.dt);
}

template <bool History> void Solver::pair_forces() {
  // Pass 1 evaluates each touching pair once, seen from its particle with the lower global
  // id, and writes what each side receives into that side's row entry. A pair with a ghost
  // is evaluated on both ranks, by the same formula on the same bits: the separation is
  // (x_lo - x_hi) + (image_lo - image_hi) with every position its owner's bits. Pass 2 sums
  // each row in global-id order. So a particle's force does not depend on the rank count,
  // and a pair of owned particles costs one contact evaluation, not two.
  auto& P = particles;
  const int nm = materials_.count();
  const double dt = settings_.dt;
  const std::size_t n = owned_.size();
  const auto& nb = list_.neighbors;
  const auto& rev = list_.reverse;
  entry_force_.resize(nb.size());
  entry_torque_.resize(nb.size());
  // Only touching entries are written; the flags (one byte each) tell pass 2 which.
  touching_.assign(nb.size(), 0);
  ContactHistory scratch;
  touching_rows_.assign(n, 0);
  const auto& eval = list_.eval;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t split = list_.split[i]; // entries from here have higher-gid partners
    for (std::int32_t e = list_.eval_offsets[i]; e < list_.eval_offsets[i + 1]; ++e) {
      const std::int32_t k = eval[e];
      const std::int32_t j = nb[k];
      const bool i_low = k >= split;
      const bool j_owned = static_cast<std::size_t>(j) < n;
      const std::size_t lo = i_low ? i : j, hi = i_low ? j : i;
      const std::int32_t k_hi = i_low ? rev[k] : -1; // hi's entry when hi is owned here
      // (x_lo - x_hi) + (image_lo - image_hi); i is owned (image 0), so only a ghost j adds
      // its image: the same value on every rank count (an owned pair's +0 changes nothing).
      Vec3 dx = P.x[lo] - P.x[hi];
      if (!j_owned) dx += i_low ? -image_[j] : image_[j];
      const double rs = P.radius[lo] + P.radius[hi];
      const double d2 = norm2(dx);
      const bool fixed = (P.flags[lo] & kFixed) && (P.flags[hi] & kFixed);
      if (d2 >= rs * rs || fixed) {
        if constexpr (History) {
          if (d2 >= rs * rs) {
            pair_history_[k] = {};
            if (k_hi >= 0) pair_history_[k_hi] = {};
          }
        }
        continue;
      }
      const PairParams& pp = materials_.pairs[P.material[lo] * nm + P.material[hi]];
      if (!pp.defined) throw_undefined_pair(P.material[lo], P.material[hi]);
      const double dist = std::sqrt(d2);
      const ContactInput c =
          sphere_sphere_contact(dx, dist, P.radius[lo], P.radius[hi], P.mass[lo], P.mass[hi],
                                P.v[lo], P.v[hi], P.w[lo], P.w[hi], dt);
      // Without history laws the per-pair state is never read: use a scratch copy.
      ContactHistory& h = History ? pair_history_[k] : (scratch = {});
      const ContactOutput out = contact_force(pp, c, h);
      const double a_lo = P.radius[lo] - 0.5 * c.overlap;
      const double a_hi = P.radius[hi] - 0.5 * c.overlap;
      const Vec3 f_hi = -out.force;
      const Vec3 t_hi = out.torque_t * (a_hi / a_lo) - out.torque_r;
      touching_[k] = 1;
      ++touching_rows_[i];
      if (i_low) {
        entry_force_[k] = out.force;
        entry_torque_[k] = out.torque_t + out.torque_r;
        if (k_hi >= 0) {
          touching_[k_hi] = 1;
          ++touching_rows_[j];
          entry_force_[k_hi] = f_hi;
          entry_torque_[k_hi] = t_hi;
          if constexpr (History) pair_history_[k_hi] = h; // both rows carry the spring
        }
      } else {
        entry_force_[k] = f_hi;
        entry_torque_[k] = t_hi;
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (touching_rows_[i] == 0) continue; // nothing to add (a free particle)
    Vec3 fi = P.f[i], ti = P.t[i];
    for (std::int32_t k = list_.offsets[i]; k < list_.offsets[i + 1]; ++k) {
      if (!touching_[k]) continue;
      fi += entry_force_[k];
      ti += entry_torque_[k];
    }
    P.f[i] = fi;
    P.t[i] = ti;
  }
}

void Solver::throw_undefined_pair(int a, int b) const {
  const std::string& na = materials_.materials[a].name;
  const std::string& nb = materials_.materials[b].name;
  throw InputError("materials '" + na + "' and '" + nb + "' touch but no [contact." + na + "." +
                   nb + "] section is given");
}

void Solver::wall_forces_on_owned() {
  auto& P = particles;
  const std::size_t nw = walls_.size();
  for (auto& wf : wall_force_) wf = {};
  if (nw == 0) return;
  const int nm = materials_.count();
  for (const std::int32_t i : owned_) {
    if (P.flags[i] & kFixed) continue;
    for (std::size_t w = 0; w < nw; ++w) {
      const Wall& wall = walls_[w];
      WallContact wc;
      ContactHistory& h = wall_history_[i * nw + w];
      if (!wall_contact(wall, P.x[i], P.radius[i], wc)) {
        h = {};
        continue;
      }
      const PairParams& pp = materials_.pairs[P.material[i] * nm + wall.material];
      if (!pp.defined)
        throw InputError("material '" + materials_.materials[P.material[i]].name +
                         "' touches a wall of material '" +
                         materials_.materials[wall.material].name +
                         "' but no [contact] section is given for the pair");
      const Vec3 w_wall = wall.axis * wall.omega;
      const ContactInput c = sphere_wall_contact(wc.n, wc.overlap, P.radius[i], P.mass[i], P.v[i],
                                                 P.w[i], wc.v_surface, w_wall, settings_.dt);
      const ContactOutput out = contact_force(pp, c, h);
      P.f[i] += out.force;
      P.t[i] += out.torque_t + out.torque_r;
      wall_force_[w] -= out.force;
    }
  }
}

void Solver::update_ghosts() {
  const double t0 = MPI_Wtime();
  halo_.update(comm_, particles);
  comm_seconds_ += MPI_Wtime() - t0;
}

void Solver::fix_blocks(double min_width) {
  settings_.min_block_width = min_width;
  settings_.balance_threshold = 0.0;
  const bool due = needs_rebuild(); // collective: asked on every rank
  if (due || !blocks_ready_ || blocks_.min_width() < min_width) {
    rebuild();
    // Forces a set-up computed (a sample's settling) are recomputed on the new partition.
    forces_valid_ = false;
  }
}

void Solver::prepare_forces() {
  if (forces_valid_) return;
  // The state may have been edited since the last rebuild (initial velocities): refresh
  // the ghosts from their owners before the first forces.
  if (needs_rebuild())
    rebuild();
  else
    update_ghosts();
  compute_forces();
  forces_valid_ = true;
}

void Solver::kick_drift_owned() {
  auto& P = particles;
  const double dt = settings_.dt;
  for (const std::int32_t i : owned_) {
    if (P.flags[i] & kFixed) continue;
    half_kick(P.v[i], P.w[i], P.f[i], P.t[i], P.mass[i], P.inertia[i], settings_.gravity, dt,
              settings_.rotation);
    drift(P.x[i], P.v[i], dt);
  }
}

void Solver::advance_clock() {
  const double dt = settings_.dt;
  for (Wall& w : walls_) w.point += w.velocity * dt;
  for (auto& c : contributors_) c->advance(time + dt, dt);
  time += dt;
  ++steps;
  ++steps_since_build_;
  insert_due();
}

void Solver::finish_step(bool rebuild_now) {
  if (rebuild_now)
    rebuild();
  else
    update_ghosts();
  compute_forces();
  auto& P = particles;
  for (const std::int32_t i : owned_) {
    if (P.flags[i] & kFixed) continue;
    half_kick(P.v[i], P.w[i], P.f[i], P.t[i], P.mass[i], P.inertia[i], settings_.gravity,
              settings_.dt, settings_.rotation);
    if (!std::isfinite(P.v[i].x + P.v[i].y + P.v[i].z))
      throw RunError("particle " + std::to_string(P.gid[i]) +
                     " has a non-finite velocity at t = " + std::to_string(time) +
                     " s: the time step is too large for the contact "
                     "stiffness (lower [simulation] timestep_fraction)");
  }
}

void Solver::step() {
  prepare_forces();
  kick_drift_owned();
  advance_clock();
  finish_step(needs_rebuild());
}

Solver::Energies Solver::energies() const {
  double local[3] = {0, 0, 0};
  const auto& P = particles;
  for (const std::int32_t i : owned_) {
    if (P.flags[i] & kFixed) continue;
    local[0] += 0.5 * P.mass[i] * norm2(P.v[i]);
    local[1] += 0.5 * P.inertia[i] * norm2(P.w[i]);
    local[2] -= P.mass[i] * dot(settings_.gravity, P.x[i]);
  }
  double global[3];
  MPI_Allreduce(local, global, 3, MPI_DOUBLE, MPI_SUM, comm_);
  return {global[0], global[1], global[2]};
}

double Solver::max_speed() const {
  double local = 0.0;
  for (const std::int32_t i : owned_) local = std::max(local, norm(particles.v[i]));
  double global = 0.0;
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return global;
}

std::vector<Vec3> Solver::wall_forces() const {
  std::vector<double> local(3 * walls_.size()), global(3 * walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    local[3 * w] = wall_force_[w].x;
    local[3 * w + 1] = wall_force_[w].y;
    local[3 * w + 2] = wall_force_[w].z;
  }
  MPI_Allreduce(local.data(), global.data(), static_cast<int>(local.size()), MPI_DOUBLE, MPI_SUM,
                comm_);
  std::vector<Vec3> out(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w)
    out[w] = {global[3 * w], global[3 * w + 1], global[3 * w + 2]};
  return out;
}

} // namespace pstac::dem
