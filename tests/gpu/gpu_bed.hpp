// Test beds shared by the GPU tests: jittered polydisperse lattices with their pair tables.
#pragma once

#include "dem/contact/linear_normal.hpp"
#include "dem/contact_rows.hpp"
#include "dem/domain.hpp"
#include "dem/materials.hpp"
#include "dem/particles.hpp"
#include "dem/solver.hpp"
#include "dem/walls.hpp"
#include "device_info.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <mpi.h>
#include <random>
#include <utility>
#include <vector>

namespace pstac::gputest {

// nx × ny × nz spheres of diameter d (±10 %) on a lattice of spacing 1.1 d with a jitter of
// ±0.04 d and random velocities up to `speed`, starting at height z0.
inline dem::ParticleStore jittered_lattice(int nx, int ny, int nz, double d, double z0,
                                           double speed, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dem::ParticleStore p;
  const double s = 1.1 * d;
  std::int64_t id = 0;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Vec3 x{(i + 0.5) * s + 0.04 * d * u(rng), (j + 0.5) * s + 0.04 * d * u(rng),
                     z0 + (k + 0.5) * s + 0.04 * d * u(rng)};
        const std::size_t a = p.add(id++, x, 0.5 * d * (1.0 + 0.1 * u(rng)), 2500.0, 0);
        p.v[a] = Vec3{u(rng), u(rng), u(rng)} * speed;
      }
  return p;
}

// One material ("glass") with a linear normal law (fixed kn) and the given tangential law;
// walls use the same pair (material 0).
inline dem::MaterialTable one_material(dem::TangentialLaw tangential, double kn, double friction) {
  dem::MaterialTable t;
  t.materials.push_back({"glass", 2500.0, 0.0, 0.0});
  dem::PairParams p;
  p.normal = dem::NormalLaw::Linear;
  p.tangential = tangential;
  p.kn_fixed = kn;
  p.restitution = 0.6;
  p.damping_ratio = dem::linear_damping_ratio(0.6);
  p.friction = friction;
  p.defined = true;
  t.pairs.push_back(p);
  return t;
}

inline dem::Wall plane(const Vec3& point, const Vec3& normal) {
  dem::Wall w;
  w.type = dem::WallType::Plane;
  w.point = point;
  w.axis = normal;
  return w;
}

// Prints the device; without one prints SKIP and returns false (the test then exits 77).
inline bool device_or_skip() {
  if (cuda::device_count() == 0) {
    std::printf("SKIP  no CUDA device visible\n");
    return false;
  }
  std::printf("device: %s\n", cuda::device_description(0).c_str());
  return true;
}

// main() of a single-process GPU test: MPI up, exit 77 (skipped) without a device, else the
// exit code of `body()` (true: pass).
template <class Body> int gpu_test_main(int argc, char** argv, Body&& body) {
  MPI_Init(&argc, &argv);
  if (!device_or_skip()) {
    MPI_Finalize();
    return 77;
  }
  const bool ok = body();
  MPI_Finalize();
  return ok ? 0 : 1;
}

// A CPU-GPU comparison must have judged at least two checkpoints before round-off grew to
// the motion's size (see test_device_agreement.cpp).
inline bool enough_checkpoints(const char* what, int compared) {
  if (compared >= 2) return true;
  std::printf("FAIL  %s: only %d checkpoints before round-off saturates\n", what, compared);
  return false;
}

// The yardstick's start: positions moved by up to 1e-11 d per axis (fixed seed), about a
// hundred times the round-off CPU and GPU inject over a run (see test_device_agreement.cpp).
inline void perturb_positions(std::vector<Vec3>& x, double d) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Vec3& p : x) p += Vec3{u(rng), u(rng), u(rng)} * (1e-11 * d);
}

// A deterministic case for CPU-GPU comparisons.
struct Case {
  const char* name;
  dem::Domain domain;
  std::vector<dem::Wall> walls;
  dem::MaterialTable materials;
  dem::SolverSettings settings;
  dem::ParticleStore particles;
};

// 2880 spheres fall onto a floor in a box periodic in x and y: slider, rotation off.
inline Case slider_periodic_case(double d) {
  Case c{"slider, rotation off, periodic x y", {}, {}, {}, {}, {}};
  c.domain.lo = {0, 0, 0};
  c.domain.hi = {12 * 1.1 * d, 12 * 1.1 * d, 40 * d};
  c.domain.periodic[0] = c.domain.periodic[1] = true;
  c.walls.push_back(plane({0, 0, 0}, {0, 0, 1}));
  c.materials = one_material(dem::TangentialLaw::Slider, 2000.0, 0.5);
  c.settings.dt = 1e-5;
  c.settings.rotation = false;
  c.settings.skin = 0.2 * 1.1 * d;
  c.particles = jittered_lattice(12, 12, 20, d, 0.2 * d, 0.05, 11);
  return c;
}

// 2940 spheres fall into a rotating cylindrical vessel: tangential history, rotation on.
inline Case history_cylinder_case(double d) {
  Case c{"history, rotation on, rotating cylinder", {}, {}, {}, {}, {}};
  const double R = 11.5 * d, half = 7 * 1.1 * d;
  c.domain.lo = {-R - d, -R - d, 0};
  c.domain.hi = {R + d, R + d, 40 * d};
  c.walls.push_back(plane({0, 0, 0}, {0, 0, 1}));
  dem::Wall cyl;
  cyl.type = dem::WallType::CylinderInside;
  cyl.point = {0, 0, 0};
  cyl.axis = {0, 0, 1};
  cyl.radius = R;
  cyl.omega = 3.0;
  c.walls.push_back(cyl);
  c.materials = one_material(dem::TangentialLaw::History, 2000.0, 0.5);
  c.settings.dt = 1e-5;
  c.settings.rotation = true;
  c.settings.skin = 0.2 * 1.1 * d;
  c.particles = jittered_lattice(14, 14, 15, d, 0.2 * d, 0.05, 12);
  for (Vec3& x : c.particles.x) x.x -= half, x.y -= half;
  return c;
}

// How far two runs of the same particles are apart.
struct Deviation {
  double x = 0.0, v = 0.0; // max |Δx| / d, max |Δv| / max |v|
  bool same_particles = true;
};

// Compares the particles of a and b by gid (any store with gid, x, v and size(): a
// ParticleStore or dem::GatheredParticles); positions by minimum image, since two runs wrap
// across periodic sides at different steps.
template <class A, class B>
Deviation compare(const A& a, const B& b, double d, const dem::Domain& dom) {
  Deviation dev;
  std::map<std::int64_t, std::size_t> where;
  for (std::size_t i = 0; i < b.size(); ++i) where[b.gid[i]] = i;
  dev.same_particles = a.size() == b.size();
  double vmax = 1e-300;
  for (const Vec3& v : a.v) vmax = std::max(vmax, norm(v));
  for (std::size_t i = 0; i < a.size(); ++i) {
    auto it = where.find(a.gid[i]);
    if (it == where.end()) {
      dev.same_particles = false;
      continue;
    }
    dev.x = std::max(dev.x, norm(dom.displacement(a.x[i], b.x[it->second])) / d);
    dev.v = std::max(dev.v, norm(a.v[i] - b.v[it->second]) / vmax);
  }
  return dev;
}

using SpringMap = std::map<std::pair<std::int64_t, std::int64_t>, Vec3>;

// Every pair's tangential spring seen from its lower-gid particle (as the solver stores it),
// keyed by (lower gid, higher gid), gathered on rank 0 (empty elsewhere). Each pair is taken
// from the row of its lower-gid particle, which exactly one rank owns.
inline SpringMap springs(const dem::Solver& s) {
  const dem::NeighborList& nl = s.neighbor_list();
  const auto& h = s.pair_history();
  const auto& P = s.particles;
  std::vector<double> mine;
  const bool history = h.size() == nl.entry_count(); // no springs kept without history laws
  for (std::size_t i = 0; history && i < s.owned_count(); ++i)
    for (std::int32_t k = nl.split[i]; k < nl.offsets[i + 1]; ++k) {
      if (dem::at_rest(h[k])) continue;
      const Vec3& t = h[k].tangential;
      mine.insert(mine.end(), {static_cast<double>(P.gid[i]),
                               static_cast<double>(P.gid[nl.neighbors[k]]), t.x, t.y, t.z});
    }
  int rank = 0, nranks = 1;
  MPI_Comm_rank(s.comm(), &rank);
  MPI_Comm_size(s.comm(), &nranks);
  int count = static_cast<int>(mine.size());
  std::vector<int> counts(nranks), offsets(nranks, 0);
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, s.comm());
  for (int r = 1; r < nranks; ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
  std::vector<double> all(rank == 0 ? offsets[nranks - 1] + counts[nranks - 1] : 0);
  MPI_Gatherv(mine.data(), count, MPI_DOUBLE, all.data(), counts.data(), offsets.data(), MPI_DOUBLE,
              0, s.comm());
  SpringMap out;
  for (std::size_t q = 0; q + 4 < all.size(); q += 5)
    out[{static_cast<std::int64_t>(all[q]), static_cast<std::int64_t>(all[q + 1])}] = {
        all[q + 2], all[q + 3], all[q + 4]};
  return out;
}

// max |ξ_a - ξ_b| over the pairs of either set (a missing one counts as zero) / max |ξ_a|.
inline double spring_difference(const SpringMap& a, const SpringMap& b) {
  double diff = 0.0, scale = 1e-300;
  for (const auto& [key, xa] : a) {
    scale = std::max(scale, norm(xa));
    const auto it = b.find(key);
    diff = std::max(diff, norm(xa - (it == b.end() ? Vec3{} : it->second)));
  }
  for (const auto& [key, xb] : b)
    if (a.find(key) == a.end()) diff = std::max(diff, norm(xb));
  return a.empty() && b.empty() ? 0.0 : diff / scale;
}

// The same map from a device's downloaded rows (DeviceDem::download_histories), row i
// belonging to gid[i].
inline SpringMap springs(const std::vector<std::int64_t>& gid, const dem::ContactRows& rows) {
  SpringMap out;
  for (std::size_t i = 0; i < rows.rows(); ++i)
    for (std::int32_t k = rows.begin(i); k < rows.end(i); ++k)
      if (rows.partner(k) > gid[i]) out[{gid[i], rows.partner(k)}] = rows.history(k).tangential;
  return out;
}

} // namespace pstac::gputest
