#include "dem/gather.hpp"

#include "dem/particle_record.hpp"
#include "dem/solver.hpp"
#include "parallel/gather.hpp"

#include <algorithm>
#include <numeric>

namespace pstac::dem {

namespace {

// One particle as a fixed record of doubles, so that a single Gatherv moves them all:
// gid, x(3), v(3), radius, mass, material, flags. gids stay below 2^53, so a double carries
// them exactly.
constexpr int kRecord = 11;

void pack_record(const ParticleStore& P, std::size_t i, std::vector<double>& send) {
  send.insert(send.end(), {static_cast<double>(P.gid[i]), P.x[i].x, P.x[i].y, P.x[i].z, P.v[i].x,
                           P.v[i].y, P.v[i].z, P.radius[i], P.mass[i],
                           static_cast<double>(P.material[i]), static_cast<double>(P.flags[i])});
}

// Collects every rank's records on `root` (every rank for root = -1), ordered by gid.
GatheredParticles gather_records(const std::vector<double>& send, MPI_Comm comm, int root) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const bool receives = root < 0 || rank == root;
  const std::vector<double> all = parallel::gather_doubles(send, comm, root);
  GatheredParticles g;
  if (!receives) return g;
  const std::size_t n = all.size() / kRecord;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return all[a * kRecord] < all[b * kRecord]; });
  for (const std::size_t k : order) {
    const double* r = &all[k * kRecord];
    g.gid.push_back(static_cast<std::int64_t>(r[0]));
    g.x.push_back({r[1], r[2], r[3]});
    g.v.push_back({r[4], r[5], r[6]});
    g.radius.push_back(r[7]);
    g.mass.push_back(r[8]);
    g.material.push_back(static_cast<std::int32_t>(r[9]));
    g.flags.push_back(static_cast<std::uint32_t>(r[10]));
  }
  return g;
}

GatheredParticles gather_if(const Solver& solver, int root, const Vec3* lo, const Vec3* hi) {
  const auto& P = solver.particles;
  const auto& owned = solver.owned_indices();
  std::vector<double> send;
  send.reserve(owned.size() * kRecord);
  for (const std::int32_t i : owned) {
    if (lo) {
      const Vec3& x = P.x[i];
      const double r = P.radius[i];
      if (x.x + r < lo->x || x.y + r < lo->y || x.z + r < lo->z || x.x - r > hi->x ||
          x.y - r > hi->y || x.z - r > hi->z)
        continue;
    }
    pack_record(P, static_cast<std::size_t>(i), send);
  }
  return gather_records(send, solver.comm(), root);
}

} // namespace

GatheredParticles gather_store(const ParticleStore& owned, MPI_Comm comm, int root) {
  std::vector<double> send;
  send.reserve(owned.size() * kRecord);
  for (std::size_t i = 0; i < owned.size(); ++i) pack_record(owned, i, send);
  return gather_records(send, comm, root);
}

ParticleStore owned_particles(const Solver& solver) {
  ParticleStore out;
  const auto& P = solver.particles;
  out.reserve(solver.owned_count());
  std::vector<double> rec;
  for (const std::int32_t i : solver.owned_indices()) {
    rec.clear();
    pack_state(P, i, {}, rec);
    unpack_state(rec.data(), out);
  }
  return out;
}

GatheredParticles gather_owned(const Solver& solver, int root) {
  return gather_if(solver, root, nullptr, nullptr);
}

GatheredParticles gather_owned_in_box(const Solver& solver, int root, const Vec3& lo,
                                      const Vec3& hi) {
  return gather_if(solver, root, &lo, &hi);
}

} // namespace pstac::dem
