#include "dem/halo.hpp"

#include "dem/particle_record.hpp"
#include "parallel/exchange.hpp"

#include <algorithm>

namespace pstac::dem {

namespace {
constexpr int kUpdateWords = 9; // x, v, w
constexpr int kHaloTag = 4101;
} // namespace

void Halo::reset(int nranks, int rank) {
  rank_ = rank;
  to_.assign(nranks, {});
  peers_out_.clear();
  peers_in_.clear();
  in_first_.clear();
  ghosts_ = 0;
}

void Halo::add(int rank, std::int32_t i, const Vec3& shift) {
  to_[rank].index.push_back(i);
  to_[rank].shift.push_back(shift);
}

void Halo::create_ghosts(MPI_Comm comm, ParticleStore& p, std::vector<Vec3>& image) {
  constexpr int kGhostWords = kStateWords + 3; // state, then the image shift
  const int nranks = static_cast<int>(to_.size());
  std::vector<std::vector<double>> out(nranks);
  for (int r = 0; r < nranks; ++r) {
    if (r == rank_) continue;
    out[r].reserve(to_[r].index.size() * kGhostWords);
    for (std::size_t k = 0; k < to_[r].index.size(); ++k) {
      pack_state(p, to_[r].index[k], {}, out[r]);
      const Vec3& s = to_[r].shift[k];
      out[r].insert(out[r].end(), {s.x, s.y, s.z});
    }
  }
  const parallel::Received in = parallel::exchange_all(comm, out);

  const std::size_t first = p.size();
  image.assign(first, Vec3{});
  self_first_ = first;
  const Target& self = to_[rank_];
  std::vector<double> rec;
  for (std::size_t k = 0; k < self.index.size(); ++k) {
    rec.clear();
    pack_state(p, self.index[k], {}, rec);
    unpack_state(rec.data(), p);
    image.push_back(self.shift[k]);
  }
  send_.clear();
  recv_.clear();
  for (int r = 0; r < nranks; ++r) {
    if (r != rank_ && !to_[r].index.empty()) {
      peers_out_.push_back(r);
      send_.emplace_back(to_[r].index.size() * kUpdateWords);
    }
    if (in.counts[r] == 0) continue;
    peers_in_.push_back(r);
    in_first_.push_back(p.size());
    recv_.emplace_back(static_cast<std::size_t>(in.counts[r]) / kGhostWords * kUpdateWords);
    for (int q = in.offsets[r]; q < in.offsets[r] + in.counts[r]; q += kGhostWords) {
      const double* rec_in = in.data.data() + q;
      unpack_state(rec_in, p);
      image.push_back({rec_in[kStateWords], rec_in[kStateWords + 1], rec_in[kStateWords + 2]});
    }
  }
  for (std::size_t g = first; g < p.size(); ++g) p.flags[g] |= kGhost;
  ghosts_ = p.size() - first;
}

void Halo::update(MPI_Comm comm, ParticleStore& p) {
  // Ghosts hold their owner's position bits (the image shift is kept apart), so a pair's
  // separation is formed the same way on every rank count.
  const Target& self = to_[rank_];
  for (std::size_t k = 0; k < self.index.size(); ++k) {
    const std::int32_t i = self.index[k];
    const std::size_t g = self_first_ + k;
    p.x[g] = p.x[i];
    p.v[g] = p.v[i];
    p.w[g] = p.w[i];
  }
  if (peers_out_.empty() && peers_in_.empty()) return;
  for (std::size_t k = 0; k < peers_out_.size(); ++k) {
    const Target& t = to_[peers_out_[k]];
    double* b = send_[k].data();
    for (std::size_t m = 0; m < t.index.size(); ++m) {
      const std::int32_t i = t.index[m];
      const Vec3& x = p.x[i];
      const double vals[kUpdateWords] = {x.x,      x.y,      x.z,      p.v[i].x, p.v[i].y,
                                         p.v[i].z, p.w[i].x, p.w[i].y, p.w[i].z};
      for (int c = 0; c < kUpdateWords; ++c) *b++ = vals[c];
    }
  }
  parallel::exchange_peers(comm, peers_out_, send_, peers_in_, recv_, kHaloTag);
  for (std::size_t k = 0; k < peers_in_.size(); ++k) {
    const double* b = recv_[k].data();
    const std::size_t n = recv_[k].size() / kUpdateWords;
    for (std::size_t m = 0; m < n; ++m, b += kUpdateWords) {
      const std::size_t g = in_first_[k] + m;
      p.x[g] = {b[0], b[1], b[2]};
      p.v[g] = {b[3], b[4], b[5]};
      p.w[g] = {b[6], b[7], b[8]};
    }
  }
}

std::vector<std::int32_t> Halo::sources() const {
  std::vector<std::int32_t> out;
  for (const Target& t : to_) out.insert(out.end(), t.index.begin(), t.index.end());
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::size_t Halo::words_sent() const {
  std::size_t n = 0;
  for (const auto& b : send_) n += b.size();
  return n;
}

} // namespace pstac::dem
