#include "mesh/mesh_history.hpp"

namespace pstac::mesh {

void MeshContactHistory::springs(std::int64_t gid, std::span<const MeshContact> contacts,
                                 std::vector<dem::ContactHistory*>& out) {
  out.clear();
  const int count = static_cast<int>(contacts.size());
  Last& last = last_[gid];
  const bool single_before = last.count == 1 && last.stamp == stamp_ - 1;
  for (const MeshContact& c : contacts) {
    const Key key{gid, feature_key(c.feature)};
    auto it = springs_.find(key);
    if (it == springs_.end()) {
      Spring s;
      if (count == 1 && single_before && last.feature != key.feature) {
        // Carry-over (see the header): the one contact moved to a neighbouring feature.
        auto old = springs_.find(Key{gid, last.feature});
        if (old != springs_.end()) {
          s.h = old->second.h;
          springs_.erase(old);
        }
      }
      it = springs_.emplace(key, s).first;
    }
    it->second.stamp = stamp_;
    out.push_back(&it->second.h);
  }
  last.feature = count == 1 ? feature_key(contacts[0].feature) : 0;
  last.count = count;
  last.stamp = stamp_;
}

void MeshContactHistory::end_step() {
  std::erase_if(springs_, [&](const auto& kv) { return kv.second.stamp != stamp_; });
  std::erase_if(last_, [&](const auto& kv) { return kv.second.stamp != stamp_; });
}

void MeshContactHistory::clear() {
  springs_.clear();
  last_.clear();
}

namespace {
// Feature ids are 64-bit: two exact 32-bit halves in doubles.
void put_feature(std::uint64_t f, std::vector<double>& out) {
  out.push_back(static_cast<double>(f >> 32));
  out.push_back(static_cast<double>(f & 0xffffffffULL));
}
std::uint64_t get_feature(const double* in) {
  return (static_cast<std::uint64_t>(in[0]) << 32) | static_cast<std::uint64_t>(in[1]);
}
} // namespace

void MeshContactHistory::take(const std::unordered_set<std::int64_t>& gids,
                              std::unordered_map<std::int64_t, std::vector<double>>& out) {
  if (gids.empty() || (springs_.empty() && last_.empty())) return;
  std::unordered_map<std::int64_t, std::vector<double>> springs;
  for (auto it = springs_.begin(); it != springs_.end();) {
    if (!gids.count(it->first.gid)) {
      ++it;
      continue;
    }
    auto& w = springs[it->first.gid];
    put_feature(it->first.feature, w);
    const dem::ContactHistory& h = it->second.h;
    w.push_back(static_cast<double>(it->second.stamp));
    dem::pack_history(h, w);
    it = springs_.erase(it);
  }
  for (const std::int64_t gid : gids) {
    auto s = springs.find(gid);
    auto l = last_.find(gid);
    if (s == springs.end() && l == last_.end()) continue;
    std::vector<double>& w = out[gid];
    const std::size_t n = s == springs.end() ? 0 : s->second.size() / kSpringWords;
    w.push_back(static_cast<double>(n));
    if (n > 0) w.insert(w.end(), s->second.begin(), s->second.end());
    w.push_back(l == last_.end() ? 0.0 : 1.0);
    if (l != last_.end()) {
      put_feature(l->second.feature, w);
      w.push_back(static_cast<double>(l->second.count));
      w.push_back(static_cast<double>(l->second.stamp));
      last_.erase(l);
    }
  }
}

void MeshContactHistory::put(std::int64_t gid, std::span<const double> words) {
  const double* in = words.data();
  const auto n = static_cast<std::size_t>(*in++);
  for (std::size_t k = 0; k < n; ++k, in += kSpringWords) {
    Spring& s = springs_[Key{gid, get_feature(in)}];
    s.stamp = static_cast<long>(in[2]);
    s.h = dem::unpack_history(in + 3);
  }
  if (*in++ != 0.0) {
    Last& l = last_[gid];
    l.feature = get_feature(in);
    l.count = static_cast<int>(in[2]);
    l.stamp = static_cast<long>(in[3]);
  }
}

} // namespace pstac::mesh
