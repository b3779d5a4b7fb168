#include "dem/solver.hpp"

#include "core/error.hpp"
#include "dem/contact/contact_law.hpp"
#include "dem/contact_rows.hpp"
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
        // Most particles touch no wall: reading a spring that is already zero costs less
        // than writing it (no law keeps one: never read at all).
        if (need_history_ && !at_rest(h)) h = {};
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

namespace {

// The arrays a kick reads and writes, as plain pointers: through the vectors' own members the
// compiler reloads every array's address after each store (a double store might alias them).
struct KickArrays {
  Vec3 *x, *v, *w;
  const Vec3 *f, *t;
  const double *mass, *inertia;
  const std::uint32_t* flags;
  explicit KickArrays(ParticleStore& P)
      : x(P.x.data()), v(P.v.data()), w(P.w.data()), f(P.f.data()), t(P.t.data()),
        mass(P.mass.data()), inertia(P.inertia.data()), flags(P.flags.data()) {}
};

} // namespace

int Solver::kick_drift(bool check) {
  const KickArrays a(particles);
  const double dt = settings_.dt;
  const Vec3 g = settings_.gravity;
  const bool rotation = settings_.rotation;
  const double limit2 = 0.25 * settings_.skin * settings_.skin;
  const std::size_t built = check ? std::min(x_at_build_.size(), owned_.size()) : 0;
  const Vec3* xb = x_at_build_.data();
  const std::int32_t* own = owned_.data();
  const std::size_t n = owned_.size();
  bool moved = false;
  for (std::size_t k = 0; k < n; ++k) {
    const std::int32_t i = own[k];
    if (!(a.flags[i] & kFixed)) {
      half_kick(a.v[i], a.w[i], a.f[i], a.t[i], a.mass[i], a.inertia[i], g, dt, rotation);
      drift(a.x[i], a.v[i], dt);
    }
    // Fixed particles too: a scenario may move them by hand.
    if (static_cast<std::size_t>(i) < built) moved |= norm2(a.x[i] - xb[i]) > limit2;
  }
  return moved ? 1 : 0;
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
  const KickArrays a(P);
  const double dt = settings_.dt;
  const Vec3 g = settings_.gravity;
  const bool rotation = settings_.rotation;
  // The finiteness test without a branch per particle (it sat on the kick's dependency
  // chain); the culprit is looked for only when there is one.
  bool finite = true;
  for (const std::int32_t i : owned_) {
    if (a.flags[i] & kFixed) continue;
    half_kick(a.v[i], a.w[i], a.f[i], a.t[i], a.mass[i], a.inertia[i], g, dt, rotation);
    finite &= std::isfinite(a.v[i].x + a.v[i].y + a.v[i].z);
  }
  if (finite) return;
  for (const std::int32_t i : owned_)
    if (!(P.flags[i] & kFixed) && !std::isfinite(P.v[i].x + P.v[i].y + P.v[i].z))
      throw RunError("particle " + std::to_string(P.gid[i]) +
                     " has a non-finite velocity at t = " + std::to_string(time) +
                     " s: the time step is too large for the contact "
                     "stiffness (lower [simulation] timestep_fraction)");
}

void Solver::step() {
  prepare_forces();
  const bool by_displacement = settings_.rebuild != NeighborList::Mode::Interval;
  const int moved = kick_drift(by_displacement);
  advance_clock();
  finish_step(rebuild_due(by_displacement ? moved : -1));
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
