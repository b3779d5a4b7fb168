#include "cfd/fluid_halo.hpp"

#include "core/error.hpp"

#include <map>

namespace pstac::cfd {

bool resolve_element(const FluidLayout& layout, Loc loc, const std::array<int, 3>& index,
                     std::array<int, 3>& wrapped, int& patch) {
  const FluidGrid& g = layout.grid();
  std::array<int, 3> pc{};
  for (int a = 0; a < 3; ++a) {
    const int n = g.cells(a);
    int i = index[a];
    const bool face = face_axis(loc) == a;
    if (g.periodic(a)) {
      i = ((i % n) + n) % n;
    } else if (i < 0 || i > n || (i == n && !face)) {
      return false;
    }
    wrapped[a] = i;
    pc[a] = i == n ? layout.patch_along(a, n - 1) : layout.patch_along(a, i);
  }
  patch = layout.patch_index(pc);
  return true;
}

bool owns_element(const FluidLayout& layout, int k, Loc loc, const std::array<int, 3>& index) {
  std::array<int, 3> w{};
  int p = -1;
  return resolve_element(layout, loc, index, w, p) && w == index && p == layout.local()[k];
}

FluidHalo::FluidHalo(const FluidLayout& layout, Loc loc) : loc_(loc), comm_(layout.comm()) {
  int nranks = 1;
  MPI_Comm_size(comm_, &nranks);
  const int me = layout.rank();
  std::vector<PatchArray> shape;
  for (std::size_t k = 0; k < layout.local().size(); ++k)
    shape.push_back(layout.make_array(static_cast<int>(k), loc));
  // What this rank needs from each other rank: (patch, wrapped index), and where it goes.
  std::map<int, std::vector<int>> requests;
  std::map<int, std::vector<std::pair<int, std::size_t>>> arrivals;
  for (std::size_t k = 0; k < shape.size(); ++k) {
    const PatchArray& s = shape[k];
    std::array<int, 3> x{}, w{};
    for (x[2] = s.first(2); x[2] < s.last(2); ++x[2])
      for (x[1] = s.first(1); x[1] < s.last(1); ++x[1])
        for (x[0] = s.first(0); x[0] < s.last(0); ++x[0]) {
          int p = -1;
          if (!resolve_element(layout, loc, x, w, p)) continue;
          if (w == x && p == layout.local()[k]) continue;
          const std::size_t dst = s.offset(x[0], x[1], x[2]);
          const int owner = layout.patch(p).owner;
          if (owner == me) {
            const int src_k = layout.local_of(p);
            local_.push_back(
                {static_cast<int>(k), dst, src_k, shape[src_k].offset(w[0], w[1], w[2])});
          } else {
            auto& r = requests[owner];
            r.insert(r.end(), {p, w[0], w[1], w[2]});
            arrivals[owner].push_back({static_cast<int>(k), dst});
          }
        }
  }
  std::vector<int> send_counts(nranks, 0), recv_counts(nranks, 0);
  for (const auto& [r, v] : requests) send_counts[r] = static_cast<int>(v.size());
  MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm_);
  std::vector<int> sdispl(nranks, 0), rdispl(nranks, 0);
  for (int r = 1; r < nranks; ++r) {
    sdispl[r] = sdispl[r - 1] + send_counts[r - 1];
    rdispl[r] = rdispl[r - 1] + recv_counts[r - 1];
  }
  std::vector<int> sendbuf(sdispl[nranks - 1] + send_counts[nranks - 1]);
  for (const auto& [r, v] : requests) std::copy(v.begin(), v.end(), sendbuf.begin() + sdispl[r]);
  std::vector<int> recvbuf(rdispl[nranks - 1] + recv_counts[nranks - 1]);
  MPI_Alltoallv(sendbuf.data(), send_counts.data(), sdispl.data(), MPI_INT, recvbuf.data(),
                recv_counts.data(), rdispl.data(), MPI_INT, comm_);
  for (int r = 0; r < nranks; ++r) {
    if (send_counts[r] == 0 && recv_counts[r] == 0) continue;
    Peer peer;
    peer.rank = r;
    if (auto it = arrivals.find(r); it != arrivals.end()) peer.recv = it->second;
    for (int q = rdispl[r]; q < rdispl[r] + recv_counts[r]; q += 4) {
      const int k = layout.local_of(recvbuf[q]);
      if (k < 0) throw RunError("fluid halo: a rank asked for a patch this rank does not own");
      peer.send.push_back({k, shape[k].offset(recvbuf[q + 1], recvbuf[q + 2], recvbuf[q + 3])});
    }
    peers_.push_back(std::move(peer));
  }
}

void FluidHalo::exchange(std::vector<PatchArray>& parts) const {
  transfer(parts, false);
}

void FluidHalo::accumulate(std::vector<PatchArray>& parts) const {
  transfer(parts, true);
}

void FluidHalo::transfer(std::vector<PatchArray>& parts, bool backward) const {
  // Forward, owners' values go to the ghosts (each peer's `send` list to its `recv` list);
  // backward the same lists swap roles, ghosts are added into their owners and zeroed.
  using List = std::vector<std::pair<int, std::size_t>>;
  const auto from = [backward](const Peer& p) -> const List& { return backward ? p.recv : p.send; };
  const auto into = [backward](const Peer& p) -> const List& { return backward ? p.send : p.recv; };
  const int tag = backward ? 72 : 71;
  std::vector<std::vector<double>> in(peers_.size()), out(peers_.size());
  std::vector<MPI_Request> req;
  req.reserve(2 * peers_.size());
  for (std::size_t q = 0; q < peers_.size(); ++q) {
    in[q].resize(into(peers_[q]).size());
    if (!in[q].empty()) {
      req.emplace_back();
      MPI_Irecv(in[q].data(), static_cast<int>(in[q].size()), MPI_DOUBLE, peers_[q].rank, tag,
                comm_, &req.back());
    }
  }
  for (std::size_t q = 0; q < peers_.size(); ++q) {
    out[q].reserve(from(peers_[q]).size());
    for (const auto& [k, o] : from(peers_[q])) {
      out[q].push_back(parts[k].at_offset(o));
      if (backward) parts[k].at_offset(o) = 0.0;
    }
    if (!out[q].empty()) {
      req.emplace_back();
      MPI_Isend(out[q].data(), static_cast<int>(out[q].size()), MPI_DOUBLE, peers_[q].rank, tag,
                comm_, &req.back());
    }
  }
  for (const Copy& c : local_) {
    double& ghost = parts[c.dst_patch].at_offset(c.dst);
    double& owner = parts[c.src_patch].at_offset(c.src);
    if (backward) {
      owner += ghost;
      ghost = 0.0;
    } else {
      ghost = owner;
    }
  }
  MPI_Waitall(static_cast<int>(req.size()), req.data(), MPI_STATUSES_IGNORE);
  for (std::size_t q = 0; q < peers_.size(); ++q) {
    const List& list = into(peers_[q]);
    for (std::size_t e = 0; e < list.size(); ++e) {
      double& v = parts[list[e].first].at_offset(list[e].second);
      v = backward ? v + in[q][e] : in[q][e];
    }
  }
}

std::size_t FluidHalo::ghost_values() const {
  std::size_t n = local_.size();
  for (const auto& p : peers_) n += p.recv.size();
  return n;
}

} // namespace pstac::cfd
