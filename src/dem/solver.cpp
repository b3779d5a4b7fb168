#include "dem/solver.hpp"

#include "core/error.hpp"
#include "dem/contact/contact_law.hpp"
#include "dem/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace pstac::dem {

Solver::Solver(MPI_Comm comm, Domain domain, MaterialTable materials, std::vector<Wall> walls,
               SolverSettings settings)
    : comm_(comm), domain_(domain), materials_(std::move(materials)), walls_(std::move(walls)),
      settings_(settings) {
  MPI_Comm_rank(comm_, &rank_);
  MPI_Comm_size(comm_, &nranks_);
  list_.skin = settings_.skin;
  list_.mode = settings_.rebuild;
  list_.interval = settings_.rebuild_interval;
  for (const PairParams& p : materials_.pairs)
    need_history_ = need_history_ || p.tangential == TangentialLaw::History ||
                    p.rolling == RollingLaw::ElasticPlastic;
  wall_force_.assign(walls_.size(), Vec3{});
  owned_.resize(nranks_);
}

bool Solver::inserting() const {
  for (const Inserter& ins : inserters_)
    if (!ins.finished()) return true;
  return false;
}

void Solver::insert_due() {
  for (Inserter& ins : inserters_) {
    const std::size_t before = particles.size();
    if (ins.insert_due(time, particles, next_gid_) > 0) {
      store_changed_ = true;
      wall_history_.resize(particles.size() * walls_.size());
      for (std::size_t i = before; i < particles.size(); ++i)
        for (std::size_t w = 0; w < walls_.size(); ++w) wall_history_[i * walls_.size() + w] = {};
    }
  }
}

void Solver::adopt_particles(ParticleStore p) {
  particles = std::move(p);
  wall_history_.assign(particles.size() * walls_.size(), ContactHistory{});
  memory_.entries.clear(); // the old list does not describe the new particles
  store_changed_ = true;
  rebuild();
  forces_valid_ = false;
}

void Solver::update_ownership() {
  const std::size_t n = particles.size();
  owner_.resize(n);
  for (auto& v : owned_) v.clear();
  for (std::size_t i = 0; i < n; ++i) {
    owner_[i] = static_cast<int>(particles.gid[i] % nranks_);
    owned_[owner_[i]].push_back(static_cast<std::int32_t>(i));
  }
}

void Solver::remove_lost() {
  // Particles that left the domain through a non-periodic side are deleted (as LAMMPS does
  // with thermo_modify lost ignore) and counted. Every rank sees the same state.
  const std::size_t nw = walls_.size();
  for (std::size_t i = particles.size(); i-- > 0;) {
    domain_.wrap(particles.x[i]);
    if (domain_.inside(particles.x[i])) continue;
    const std::size_t last = particles.size() - 1;
    for (std::size_t w = 0; w < nw; ++w) wall_history_[i * nw + w] = wall_history_[last * nw + w];
    particles.swap_remove(i);
    wall_history_.resize(particles.size() * nw);
    ++lost_;
    store_changed_ = true;
  }
}

void Solver::sort_by_cell() {
  // Particles that are close in space become close in memory, so the force loop reads
  // neighbours from cache. Contact history is keyed by global id and survives reordering.
  CellGrid grid;
  double rmax = 0.0;
  for (double r : particles.radius) rmax = std::max(rmax, r);
  grid.setup(domain_, 2.0 * rmax + settings_.skin);
  grid.bin(particles.x);
  const auto& order = grid.order();
  particles.permute(order);
  const std::size_t nw = walls_.size();
  if (nw > 0) {
    std::vector<ContactHistory> wh(wall_history_.size());
    for (std::size_t k = 0; k < order.size(); ++k)
      for (std::size_t w = 0; w < nw; ++w) wh[k * nw + w] = wall_history_[order[k] * nw + w];
    wall_history_.swap(wh);
  }
}

void Solver::rebuild() {
  // Particles may also be added to `particles` directly (not through an inserter): give them
  // empty wall histories too, or remove_lost() and the wall loop index past the end.
  wall_history_.resize(particles.size() * walls_.size());
  if (need_history_) memory_.save(particles, list_);
  remove_lost();
  sort_by_cell();
  list_.build(particles, domain_);
  if (need_history_)
    memory_.restore(particles, list_);
  else
    memory_.entries.assign(list_.neighbors.size(), ContactHistory{});
  update_ownership();
  for (auto& c : contributors_) c->on_rebuild(particles);
  steps_since_build_ = 0;
  store_changed_ = false;
}

void Solver::compute_forces() {
  for (const std::int32_t i : owned_[rank_]) {
    particles.f[i] = {};
    particles.t[i] = {};
  }
  // One loop, specialised at compile time for the two cases that change its inner work:
  // a single rank owns every particle, and whether any pair law keeps contact history.
  if (nranks_ == 1)
    need_history_ ? pair_forces<true, true>() : pair_forces<true, false>();
  else
    need_history_ ? pair_forces<false, true>() : pair_forces<false, false>();
  wall_forces_on_owned();
  for (auto& c : contributors_) c->add_forces(particles, owned_[rank_], settings_.dt);
}

template <bool AllOwned, bool History> void Solver::pair_forces() {
  const std::size_t n = particles.size();
  auto& P = particles;
  const int nm = materials_.count();
  const double dt = settings_.dt;
  ContactHistory scratch;
  for (std::size_t i = 0; i < n; ++i) {
    const bool own_i = AllOwned || owner_[i] == rank_;
    const bool fixed_i = P.flags[i] & kFixed;
    const Vec3 xi = P.x[i];
    const double ri = P.radius[i];
    for (std::int32_t k = list_.offsets[i]; k < list_.offsets[i + 1]; ++k) {
      const std::int32_t j = list_.neighbors[k];
      const bool own_j = AllOwned || owner_[j] == rank_;
      if (!AllOwned && !own_i && !own_j) continue;
      const Vec3 dx = xi - P.x[j] - list_.shift(k);
      const double rs = ri + P.radius[j];
      const double d2 = norm2(dx);
      if (d2 >= rs * rs) {
        if constexpr (History) memory_.entries[k] = {};
        continue;
      }
      if (fixed_i && (P.flags[j] & kFixed)) continue;
      const PairParams& pp = materials_.pairs[P.material[i] * nm + P.material[j]];
      if (!pp.defined) throw_undefined_pair(P.material[i], P.material[j]);
      const double dist = std::sqrt(d2);
      const ContactInput c = sphere_sphere_contact(dx, dist, ri, P.radius[j], P.mass[i], P.mass[j],
                                                   P.v[i], P.v[j], P.w[i], P.w[j], dt);
      // Without history laws the per-pair state is never read: use a scratch copy.
      ContactHistory& h = History ? memory_.entries[k] : (scratch = {});
      const ContactOutput out = contact_force(pp, c, h);
      if (own_i) {
        P.f[i] += out.force;
        P.t[i] += out.torque_t + out.torque_r;
      }
      if (own_j) {
        const double a_i = ri - 0.5 * c.overlap;
        const double a_j = P.radius[j] - 0.5 * c.overlap;
        P.f[j] -= out.force;
        P.t[j] += out.torque_t * (a_j / a_i) - out.torque_r;
      }
    }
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
  for (const std::int32_t i : owned_[rank_]) {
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

void Solver::exchange() {
  if (nranks_ == 1) return;
  // Owned x, v, ω of every rank to every rank (9 doubles per particle).
  counts_.assign(nranks_, 0);
  displs_.assign(nranks_, 0);
  for (int r = 0; r < nranks_; ++r) {
    counts_[r] = static_cast<int>(owned_[r].size() * 9);
    if (r > 0) displs_[r] = displs_[r - 1] + counts_[r - 1];
  }
  send_.resize(counts_[rank_]);
  std::size_t s = 0;
  for (const std::int32_t i : owned_[rank_]) {
    for (const Vec3* a : {&particles.x[i], &particles.v[i], &particles.w[i]}) {
      send_[s++] = a->x;
      send_[s++] = a->y;
      send_[s++] = a->z;
    }
  }
  recv_.resize(displs_[nranks_ - 1] + counts_[nranks_ - 1]);
  MPI_Allgatherv(send_.data(), counts_[rank_], MPI_DOUBLE, recv_.data(), counts_.data(),
                 displs_.data(), MPI_DOUBLE, comm_);
  for (int r = 0; r < nranks_; ++r) {
    if (r == rank_) continue;
    std::size_t q = displs_[r];
    for (const std::int32_t i : owned_[r])
      for (Vec3* a : {&particles.x[i], &particles.v[i], &particles.w[i]}) {
        a->x = recv_[q++];
        a->y = recv_[q++];
        a->z = recv_[q++];
      }
  }
}

void Solver::step() {
  const double dt = settings_.dt;
  if (store_changed_ || !forces_valid_) {
    if (store_changed_) rebuild();
    compute_forces();
    forces_valid_ = true;
  }
  auto& P = particles;
  for (const std::int32_t i : owned_[rank_]) {
    if (P.flags[i] & kFixed) continue;
    half_kick(P.v[i], P.w[i], P.f[i], P.t[i], P.mass[i], P.inertia[i], settings_.gravity, dt,
              settings_.rotation);
    drift(P.x[i], P.v[i], dt);
  }
  for (Wall& w : walls_) w.point += w.velocity * dt;
  for (auto& c : contributors_) c->advance(time + dt, dt);
  exchange();
  time += dt;
  ++steps;
  ++steps_since_build_;
  insert_due();
  if (store_changed_ || list_.needs_rebuild(P, domain_, steps_since_build_)) rebuild();
  compute_forces();
  for (const std::int32_t i : owned_[rank_]) {
    if (P.flags[i] & kFixed) continue;
    half_kick(P.v[i], P.w[i], P.f[i], P.t[i], P.mass[i], P.inertia[i], settings_.gravity, dt,
              settings_.rotation);
    if (!std::isfinite(P.v[i].x + P.v[i].y + P.v[i].z))
      throw RunError("particle " + std::to_string(P.gid[i]) +
                     " has a non-finite velocity at t = " + std::to_string(time) +
                     " s: the time step is too large for the contact "
                     "stiffness (lower [simulation] timestep_fraction)");
  }
}

Solver::Energies Solver::energies() const {
  double local[3] = {0, 0, 0};
  const auto& P = particles;
  for (const std::int32_t i : owned_[rank_]) {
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
  for (const std::int32_t i : owned_[rank_]) local = std::max(local, norm(particles.v[i]));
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
