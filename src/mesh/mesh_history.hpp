// Tangential and rolling springs of particle-mesh contacts, keyed by (particle gid, feature).
#pragma once

#include "dem/contact/contact_types.hpp"
#include "dem/particle_record.hpp"
#include "mesh/mesh_contacts.hpp"

#include <cstdint>
#include <span>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace pstac::mesh {

// Keys are global ids, not store indices, so the springs survive the solver's re-sorting.
// Each step: begin_step(), springs() once per particle with contacts, end_step(), which drops
// the springs of contacts that were not seen this step (the contact ended).
//
// Carry-over: a particle rolling or sliding over a mesh moves its contact from a face to an
// edge to the next face; each is a new feature key and would restart the spring at zero
// (a spurious loss of the stored tangential force at every edge). So when a particle had
// exactly one contact on this mesh in the previous step and has exactly one now, on another
// feature, that spring moves to the new feature. With several contacts before or now no
// pairing is guessed: unmatched contacts start at zero.
class MeshContactHistory {
public:
  void begin_step() { ++stamp_; }
  // The springs of particle `gid`'s current contacts, in the order of `contacts`. The pointers
  // stay valid until end_step().
  void springs(std::int64_t gid, std::span<const MeshContact> contacts,
               std::vector<dem::ContactHistory*>& out);
  void end_step();
  std::size_t size() const { return springs_.size(); }
  // Migration: removes the springs of the particles in `gids` and returns them as words per
  // gid; put() takes them back on the receiving rank (step stamps agree on all ranks).
  void take(const std::unordered_set<std::int64_t>& gids,
            std::unordered_map<std::int64_t, std::vector<double>>& out);
  void put(std::int64_t gid, std::span<const double> words);
  void clear();

private:
  struct Key {
    std::int64_t gid;
    std::uint64_t feature;
    bool operator==(const Key& o) const { return gid == o.gid && feature == o.feature; }
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      // splitmix-style mixing: gids and feature ids are small consecutive integers.
      std::uint64_t h = static_cast<std::uint64_t>(k.gid) * 0x9E3779B97F4A7C15ULL ^ k.feature;
      h ^= h >> 31;
      h *= 0xBF58476D1CE4E5B9ULL;
      return static_cast<std::size_t>(h ^ (h >> 29));
    }
  };
  static constexpr std::size_t kSpringWords = 3 + dem::kHistoryWords; // feature (2), stamp, history
  struct Spring {
    dem::ContactHistory h{};
    long stamp = 0;
  };
  // What a particle touched in its last step with contacts.
  struct Last {
    std::uint64_t feature = 0;
    int count = 0;
    long stamp = 0;
  };
  std::unordered_map<Key, Spring, KeyHash> springs_;
  std::unordered_map<std::int64_t, Last> last_;
  long stamp_ = 0;
};

} // namespace pstac::mesh
