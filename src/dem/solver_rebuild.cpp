// Solver: what happens at a rebuild (insertion, lost particles, blocks and their owners,
// migration with contact history, ghosts, neighbour list) and the decision to rebuild.
#include "core/error.hpp"
#include "dem/gather.hpp"
#include "dem/particle_record.hpp"
#include "dem/solver.hpp"
#include "parallel/exchange.hpp"
#include "parallel/partition.hpp"

#include <algorithm>
#include <array>
#include <numeric>
#include <unordered_set>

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
    need_history_ = need_history_ || has_tangential_spring(p.tangential) ||
                    p.rolling == RollingLaw::ElasticPlastic;
  wall_force_.assign(walls_.size(), Vec3{});
}

void Solver::insert_due() {
  bool due = false;
  for (const Inserter& ins : inserters_) due = due || ins.due(time);
  if (!due) return;
  // Every rank runs every inserter on the same set of existing particles (all ranks' owned
  // ones, by gid), so new ids and positions are identical everywhere; a rank keeps the new
  // particles with gid % ranks == rank until the next rebuild moves them to their blocks.
  // Only the particles that can touch a due inserter's region take part.
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Inserter& ins : inserters_) {
    if (!ins.due(time)) continue;
    const Region& g = ins.spec().region;
    const double r = ins.spec().sizes.max_diameter();
    lo = {std::min(lo.x, g.lo.x - r), std::min(lo.y, g.lo.y - r), std::min(lo.z, g.lo.z - r)};
    hi = {std::max(hi.x, g.hi.x + r), std::max(hi.y, g.hi.y + r), std::max(hi.z, g.hi.z + r)};
  }
  const GatheredParticles all = gather_owned_in_box(*this, -1, lo, hi);
  ParticleStore scratch;
  for (std::size_t k = 0; k < all.size(); ++k)
    scratch.add(all.gid[k], all.x[k], all.radius[k], 1.0, all.material[k], all.flags[k]);
  const std::size_t existing = scratch.size();
  for (Inserter& ins : inserters_) ins.insert_due(time, scratch, next_gid_);
  if (scratch.size() == existing) return;
  std::vector<double> rec;
  for (std::size_t k = existing; k < scratch.size(); ++k) {
    if (scratch.gid[k] % nranks_ != rank_) continue;
    rec.clear();
    pack_state(scratch, k, {}, rec);
    unpack_state(rec.data(), particles);
  }
  // Rebuild at once, so that owners, ghosts and probes are right even before the next step
  // (e.g. for setting initial velocities through owned_indices()).
  rebuild();
}

bool Solver::needs_rebuild() {
  return rebuild_due(-1);
}

bool Solver::rebuild_due(int moved_locally) {
  int local = store_changed_ || particles.size() != n_local_built_;
  if (!local && settings_.rebuild == NeighborList::Mode::Interval)
    local = steps_since_build_ >= settings_.rebuild_interval;
  else if (!local && moved_locally >= 0)
    local = moved_locally;
  else if (!local) {
    const double limit2 = 0.25 * settings_.skin * settings_.skin;
    for (std::size_t i = 0; i < owned_.size() && !local; ++i)
      local = norm2(particles.x[i] - x_at_build_[i]) > limit2;
  }
  const double t0 = MPI_Wtime();
  int any = 0;
  MPI_Allreduce(&local, &any, 1, MPI_INT, MPI_LOR, comm_);
  comm_seconds_ += MPI_Wtime() - t0;
  return any != 0;
}

double Solver::cutoff() const {
  double rmax = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) rmax = std::max(rmax, particles.radius[i]);
  for (const Inserter& ins : inserters_)
    if (!ins.finished()) rmax = std::max(rmax, 0.5 * ins.spec().sizes.max_diameter());
  double global = 0.0;
  MPI_Allreduce(&rmax, &global, 1, MPI_DOUBLE, MPI_MAX, comm_);
  return 2.0 * global + settings_.skin;
}

void Solver::save_rows(std::size_t i, std::vector<std::int64_t>& partners,
                       std::vector<ContactHistory>& row) const {
  partners.clear();
  row.clear();
  if (!need_history_ || i >= list_.rows()) return;
  for (std::int32_t k = list_.offsets[i]; k < list_.offsets[i + 1]; ++k) {
    if (at_rest(pair_history_[k])) continue;
    partners.push_back(particles.gid[list_.neighbors[k]]);
    row.push_back(pair_history_[k]);
  }
}

void Solver::sync_springs() const {
  if (springs_synced_) return;
  const std::size_t owned = list_.rows();
  for (std::size_t i = 0; i < owned; ++i)
    for (std::int32_t k = list_.offsets[i]; k < list_.split[i]; ++k) {
      const std::int32_t k_lo = list_.reverse[k]; // the lower-gid partner's entry for i
      if (static_cast<std::size_t>(list_.neighbors[k]) < owned && k_lo >= 0)
        pair_history_[k] = pair_history_[k_lo];
    }
  springs_synced_ = true;
}

void Solver::owned_histories(ContactRows& rows, std::vector<ContactHistory>& walls) const {
  sync_springs();
  rows.clear();
  std::vector<std::int64_t> partners;
  std::vector<ContactHistory> row;
  for (const std::int32_t i : owned_) {
    save_rows(i, partners, row);
    for (std::size_t k = 0; k < partners.size(); ++k) rows.add(partners[k], row[k]);
    rows.end_row();
  }
  const std::size_t n = owned_.size() * walls_.size();
  walls.assign(wall_history_.begin(), wall_history_.begin() + std::min(n, wall_history_.size()));
  walls.resize(n);
}

void Solver::rebuild() {
  sync_springs(); // the rows are saved from here on
  const std::size_t nw = walls_.size();
  // The owned particles: slots [0, owned) and any appended since the last rebuild (inserted,
  // added directly or restored), whose wall and pair histories come from pending_*.
  std::vector<std::int32_t> mine(owned_);
  for (std::size_t i = n_local_built_; i < particles.size(); ++i)
    mine.push_back(static_cast<std::int32_t>(i));
  const std::size_t appended = mine.size() - owned_.size();
  while (pending_rows_.rows() < appended) pending_rows_.end_row();
  wall_history_.resize(owned_.size() * nw);
  pending_walls_.resize(appended * nw);
  wall_history_.insert(wall_history_.end(), pending_walls_.begin(), pending_walls_.end());

  const double cut = cutoff();
  cutoff_cache_ = cut;
  if (blocks_ready_ && settings_.min_block_width > 0.0 && blocks_.min_width() < cut)
    throw RunError("the neighbour cut-off (" + std::to_string(cut) +
                   " m) grew past the fixed blocks' width (a coupled run's fluid cells)");
  if (!blocks_ready_ || blocks_.min_width() < std::max(cut, settings_.min_block_width))
    setup_blocks(cut);

  // Where each particle goes: its block's owner, or nowhere if it left through an open side.
  std::vector<int> block(mine.size(), -1);
  long lost_here = 0;
  for (std::size_t m = 0; m < mine.size(); ++m) {
    Vec3& x = particles.x[mine[m]];
    domain_.wrap(x);
    if (domain_.inside(x))
      block[m] = blocks_.block_of(x);
    else
      ++lost_here;
  }
  rebalance_if_needed(mine, block);
  std::vector<int> dest(mine.size(), -1);
  for (std::size_t m = 0; m < mine.size(); ++m)
    if (block[m] >= 0) dest[m] = block_owner_[block[m]];
  migrate(mine, dest);
  long lost_all = 0;
  MPI_Allreduce(&lost_here, &lost_all, 1, MPI_LONG, MPI_SUM, comm_);
  lost_ += lost_all;
  const std::int64_t mine_now = static_cast<std::int64_t>(particles.size());
  MPI_Allreduce(&mine_now, &global_count_, 1, MPI_INT64_T, MPI_SUM, comm_);
  sort_owned();
  make_ghosts();

  list_.build(particles, owned_.size(), image_);
  if (need_history_) restore_history(saved_rows_, list_, particles, pair_history_);
  springs_known_ = false;
  saved_rows_.clear();
  x_at_build_.assign(particles.x.begin(), particles.x.begin() + owned_.size());
  n_local_built_ = particles.size();
  for (auto& c : contributors_) c->on_rebuild(particles);
  steps_since_build_ = 0;
  store_changed_ = false;
  ++rebuilds_since_balance_;
}

void Solver::setup_blocks(double cut) {
  blocks_.setup(domain_, std::max(cut, settings_.min_block_width));
  // Over two cut-offs, a pair has one periodic image in reach (rows list a partner once).
  const Vec3 L = domain_.length();
  const double len[3] = {L.x, L.y, L.z};
  for (int a = 0; a < 3; ++a)
    if (domain_.periodic[a] && len[a] <= 2.0 * cut)
      throw CollectiveInputError(
          "the periodic box is shorter than two neighbour cut-offs (" + std::to_string(2.0 * cut) +
          " m) along axis " + std::string(1, "xyz"[a]) + ": enlarge it or use smaller particles");
  // Checked on every rank (rank 0 alone partitions, and must not fail alone).
  if (blocks_.count() < nranks_)
    throw CollectiveInputError("the domain holds only " + std::to_string(blocks_.count()) +
                               " blocks of at least one neighbour cut-off (" + std::to_string(cut) +
                               " m) for " + std::to_string(nranks_) +
                               " ranks: use fewer ranks or a larger domain");
  block_owner_.assign(blocks_.count(), 0);
  blocks_ready_ = true;
  balance_.blocks = static_cast<std::size_t>(blocks_.count());
  rebuilds_since_balance_ = settings_.balance_every; // partition now, by the current work
  force_partition_ = true;
}

void Solver::rebalance_if_needed(const std::vector<std::int32_t>& mine,
                                 const std::vector<int>& block) {
  // Work of a block: its particles and their neighbour-list rows (pairs dominate the cost),
  // plus a little for empty blocks so that every rank gets some space to grow into.
  std::vector<double> local(blocks_.count(), 0.0), work(blocks_.count(), 0.0);
  for (std::size_t m = 0; m < mine.size(); ++m) {
    if (block[m] < 0) continue;
    const std::size_t i = mine[m];
    const double row = i < list_.rows() ? list_.offsets[i + 1] - list_.offsets[i] : 6.0;
    local[block[m]] += 2.0 + row;
  }
  for (double& w : local) w += 0.01;
  MPI_Allreduce(local.data(), work.data(), blocks_.count(), MPI_DOUBLE, MPI_SUM, comm_);
  balance_.imbalance = parallel::imbalance(block_owner_, work, nranks_);
  const bool due = force_partition_ || (settings_.balance_threshold > 0.0 &&
                                        balance_.imbalance > settings_.balance_threshold &&
                                        rebuilds_since_balance_ >= settings_.balance_every);
  if (!due || nranks_ == 1) {
    force_partition_ = false;
    return;
  }
  // Rank 0 partitions and broadcasts, so every rank has the very same owners.
  std::vector<int> owner;
  if (rank_ == 0) owner = parallel::partition_blocks(blocks_, work, nranks_);
  owner.resize(blocks_.count());
  MPI_Bcast(owner.data(), blocks_.count(), MPI_INT, 0, comm_);
  const double after = parallel::imbalance(owner, work, nranks_);
  if (!force_partition_) {
    balance_.last_before = balance_.imbalance;
    balance_.last_after = after;
    ++balance_.repartitions;
  }
  block_owner_ = std::move(owner);
  balance_.imbalance = after;
  rebuilds_since_balance_ = 0;
  force_partition_ = false;
}

void Solver::migrate(const std::vector<std::int32_t>& mine, const std::vector<int>& dest) {
  const std::size_t nw = walls_.size();
  const std::size_t nc = contributors_.size();
  std::unordered_set<std::int64_t> leaving;
  for (std::size_t m = 0; m < mine.size(); ++m)
    if (dest[m] >= 0 && dest[m] != rank_) leaving.insert(particles.gid[mine[m]]);
  std::vector<std::unordered_map<std::int64_t, std::vector<double>>> extra_state(nc);
  for (std::size_t c = 0; c < nc; ++c)
    contributors_[c]->take_particle_state(leaving, extra_state[c]);

  ParticleStore kept;
  kept.reserve(mine.size());
  std::vector<ContactHistory> kept_walls;
  ContactRows rows;
  std::vector<std::vector<double>> out(nranks_);
  std::vector<std::int64_t> partners;
  std::vector<ContactHistory> row;
  std::vector<std::vector<double>> extra(nc);
  std::vector<double> rec;
  const std::size_t n_owned_before = owned_.size();
  for (std::size_t m = 0; m < mine.size(); ++m) {
    if (dest[m] < 0) continue; // lost
    const std::size_t i = mine[m];
    if (m < n_owned_before) {
      save_rows(i, partners, row);
    } else {
      const std::size_t a = m - n_owned_before;
      partners.clear();
      row.clear();
      for (std::int32_t k = pending_rows_.begin(a); k < pending_rows_.end(a); ++k) {
        partners.push_back(pending_rows_.partner(k));
        row.push_back(pending_rows_.history(k));
      }
    }
    const std::span<const ContactHistory> walls(wall_history_.data() + m * nw, nw);
    if (dest[m] == rank_) {
      rec.clear();
      pack_state(particles, i, {}, rec);
      unpack_state(rec.data(), kept);
      kept_walls.insert(kept_walls.end(), walls.begin(), walls.end());
      for (std::size_t k = 0; k < partners.size(); ++k) rows.add(partners[k], row[k]);
      rows.end_row();
      continue;
    }
    for (std::size_t c = 0; c < nc; ++c) {
      auto it = extra_state[c].find(particles.gid[i]);
      extra[c] = it == extra_state[c].end() ? std::vector<double>{} : std::move(it->second);
    }
    pack_migrant(particles, i, walls, partners, row, extra, out[dest[m]]);
    ++migrated_;
  }
  const parallel::Received in = parallel::exchange_all(comm_, out);
  for (int r = 0; r < nranks_; ++r) {
    const double* p = in.data.data() + in.offsets[r];
    const double* end = p + in.counts[r];
    while (p < end)
      p += unpack_migrant(p, nw, kept, kept_walls, rows, nc,
                          [&](std::size_t c, std::int64_t gid, std::span<const double> words) {
                            if (!words.empty()) contributors_[c]->put_particle_state(gid, words);
                          });
  }
  particles = std::move(kept);
  wall_history_ = std::move(kept_walls);
  saved_rows_ = std::move(rows);
  pending_rows_.clear();
  pending_walls_.clear();
  owned_.resize(particles.size());
  std::iota(owned_.begin(), owned_.end(), 0);
}

void Solver::sort_owned() {
  // Particles that are close in space become close in memory, so the force loop reads
  // neighbours from cache. Histories are keyed by gid or move with their particle.
  CellGrid grid;
  grid.setup(domain_, std::max(cutoff_cache_, 1e-12));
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
  saved_rows_.permute(order);
}

void Solver::make_ghosts() {
  // Each owned particle is sent to the owner of every block next to its own that it is
  // within one cut-off of (so the owner's rows can reach it), once per distinct (rank,
  // image); an image on this rank itself is a ghost too. Blocks may be wider than the
  // cut-off (their number is capped), so the distance test keeps the halo one cut-off thick.
  halo_.reset(nranks_, rank_);
  const Vec3 L = domain_.length();
  // A hair over the cut-off: a partner at exactly the cut-off is never in a row anyway.
  const double reach2 = cutoff_cache_ * cutoff_cache_ * (1.0 + 1e-9);
  std::vector<std::pair<int, std::array<int, 3>>> sent;
  for (std::size_t i = 0; i < owned_.size(); ++i) {
    const Vec3& x = particles.x[i];
    sent.clear();
    for (const parallel::BlockNeighbor& n : blocks_.neighbors(blocks_.block_of(x))) {
      const int r = block_owner_[n.block];
      // Element by element: std::array's == called memcmp, 4 % of a 20k bed's run.
      const auto& im = n.image;
      if (r == rank_ && im[0] == 0 && im[1] == 0 && im[2] == 0) continue;
      const Vec3 shift{-im[0] * L.x, -im[1] * L.y, -im[2] * L.z};
      if (blocks_.distance2(n.block, x + shift) > reach2) continue;
      const auto same = [&](const std::pair<int, std::array<int, 3>>& k) {
        return k.first == r && k.second[0] == im[0] && k.second[1] == im[1] && k.second[2] == im[2];
      };
      if (std::find_if(sent.begin(), sent.end(), same) != sent.end()) continue;
      sent.push_back({r, im});
      halo_.add(r, static_cast<std::int32_t>(i), shift);
    }
  }
  const double t0 = MPI_Wtime();
  halo_.create_ghosts(comm_, particles, image_);
  comm_seconds_ += MPI_Wtime() - t0;
}

void Solver::restore(ParticleStore owned, std::vector<ContactHistory> wall_history,
                     ContactRows rows, double t, long step_count, std::int64_t next_gid,
                     long lost) {
  // The restored particles count as appended: the first rebuild sends them to their blocks.
  particles = std::move(owned);
  owned_.clear();
  n_local_built_ = 0;
  pending_walls_ = std::move(wall_history);
  pending_rows_ = std::move(rows);
  time = t;
  steps = step_count;
  next_gid_ = next_gid;
  lost_ = lost;
  store_changed_ = true;
  rebuild();
  // The checkpoint carries the forces of the step it was written at: keep them.
  forces_valid_ = true;
}

void Solver::adopt_particles(ParticleStore p, long lost) {
  restore(std::move(p), {}, {}, time, steps, next_gid_, lost);
}

void Solver::adopt_particles(ParticleStore p, std::vector<ContactHistory> wall_history,
                             ContactRows rows, long lost) {
  restore(std::move(p), std::move(wall_history), std::move(rows), time, steps, next_gid_, lost);
}

} // namespace pstac::dem
