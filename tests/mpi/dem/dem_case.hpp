// The deterministic DEM case the MPI tests share: a periodic box with walls, a random bed,
// a pour, particles leaving through the open top; three contact-law variants.
#pragma once

#include "dem/contact/hertz_normal.hpp"
#include "dem/contact/hertz_restitution.hpp"
#include "dem/gather.hpp"
#include "dem/solver.hpp"
#include "dem/timestep.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <unordered_map>
#include <vector>

namespace pstac::dem::testcase {

enum class Case { Slider, History, Hertz };

inline const char* name(Case c) {
  return c == Case::Slider    ? "linear + slider"
         : c == Case::History ? "linear + history + rolling"
                              : "hertz + history";
}

// ζ of eq. 6.2, written out.
inline double damping_ratio(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

// Particles (glass) and walls (steel), restitution 0.6, friction 0.3 everywhere.
inline MaterialTable materials(Case c) {
  MaterialTable t;
  t.materials.push_back({"glass", 2500.0, 1e7, 0.25});
  t.materials.push_back({"steel", 7800.0, 5e7, 0.3});
  t.pairs.assign(4, PairParams{});
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      PairParams& p = t.pairs[a * 2 + b];
      p.restitution = 0.6;
      p.damping_ratio = damping_ratio(0.6);
      p.friction = 0.3;
      p.v_max = 0.2;
      p.delta_max_ratio = 0.005;
      if (c != Case::Slider) {
        p.tangential = TangentialLaw::History;
        p.gt_ratio = 0.5;
      }
      if (c == Case::History) {
        p.rolling = RollingLaw::ElasticPlastic;
        p.rolling_friction = 0.05;
        p.rolling_damping_ratio = 0.3;
      }
      if (c == Case::Hertz) {
        const Material& ma = t.materials[a];
        const Material& mb = t.materials[b];
        p.normal = NormalLaw::Hertz;
        p.v_max = 1.0;
        p.e_star =
            effective_youngs_modulus(ma.youngs_modulus, ma.poisson, mb.youngs_modulus, mb.poisson);
        p.g_star =
            effective_shear_modulus(ma.youngs_modulus, ma.poisson, mb.youngs_modulus, mb.poisson);
        p.hertz_damping = hertz_damping_for_restitution(0.6);
      }
      p.defined = true;
    }
  return t;
}

inline Wall plane(const Vec3& point, const Vec3& normal) {
  Wall w;
  w.point = point;
  w.axis = normal;
  w.material = 1;
  return w;
}

// A 12 x 10 x 6.5 mm box, periodic in x, walls at y = 0, y = 10 mm and z = 0, open top.
// 300 polydisperse particles packed at random in the lower half with random velocities
// (a few shot upwards so that they leave through the top), and 60 more poured from above
// during the run.
inline std::unique_ptr<Solver> build(MPI_Comm comm, Case c) {
  Domain d;
  d.lo = {0, 0, 0};
  d.hi = {12e-3, 10e-3, 6.5e-3};
  d.periodic[0] = true;
  const std::vector<Wall> walls = {plane({0, 0, 0}, {0, 0, 1}), plane({0, 0, 0}, {0, 1, 0}),
                                   plane({0, 10e-3, 0}, {0, -1, 0})};
  const MaterialTable mats = materials(c);
  const auto sizes = SizeDistribution::normal(0.8e-3, 0.1e-3, 0.6e-3, 1.0e-3);

  SolverSettings s;
  s.gravity = {0, 0, -9.81};
  s.rotation = true;
  s.skin = 0.15e-3;
  const double rmin = 0.3e-3, mmin = 2500.0 * 4.0 / 3.0 * std::numbers::pi * rmin * rmin * rmin;
  s.dt = 0.02 * std::min(collision_time(mats.pair(0, 0), rmin, mmin, rmin, mmin),
                         collision_time(mats.pair(0, 1), rmin, mmin, 0.0, 0.0));
  auto solver = std::make_unique<Solver>(comm, d, mats, walls, s);

  InsertSpec bed;
  bed.mode = InsertSpec::Mode::Random;
  bed.region = Region::box({0, 0, 0}, {12e-3, 10e-3, 4e-3});
  bed.sizes = sizes;
  bed.density = 2500.0;
  bed.count = 300;
  bed.seed = 11;
  solver->add_inserter(bed);

  InsertSpec pour;
  pour.mode = InsertSpec::Mode::Pour;
  pour.region = Region::box({0, 0, 4.5e-3}, {12e-3, 10e-3, 6.3e-3});
  pour.sizes = sizes;
  pour.density = 2500.0;
  pour.count = 60;
  pour.rate = 60.0 / (500 * s.dt);
  pour.interval = 100 * s.dt;
  pour.start = 200 * s.dt;
  pour.velocity = {0.05, 0, -0.4};
  pour.seed = 12;
  solver->add_inserter(pour);

  solver->insert_due();
  // Random velocities from the global id, so every solver starts alike.
  auto& P = solver->particles;
  for (std::size_t i = 0; i < P.size(); ++i) {
    std::mt19937_64 rng(1000 + P.gid[i]);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    P.v[i] = {u(rng), u(rng), u(rng)};
    P.w[i] = {100 * u(rng), 100 * u(rng), 100 * u(rng)};
    if (P.gid[i] % 25 == 0) P.v[i].z = 2.0;
  }
  return solver;
}

// Owned particles of `par` against the same ids in `ref` (any rank counts).
struct Comparison {
  double max_dx = 0.0; // largest |x - x_ref| / box size
  double max_dv = 0.0; // largest |v - v_ref| / largest speed, owned particles
  long differ = 0;     // particles not bitwise equal (position or owned velocity)
  long missing = 0;    // ids not in the reference
};

inline Comparison compare(const Solver& par, const Solver& ref) {
  Comparison c;
  std::unordered_map<std::int64_t, std::size_t> at;
  // Owned particles only: ghosts are periodic images or other ranks' particles.
  for (const std::int32_t i : ref.owned_indices()) at[ref.particles.gid[i]] = i;
  double vmax = 0.0;
  for (const std::int32_t i : ref.owned_indices()) vmax = std::max(vmax, norm(ref.particles.v[i]));
  const double L = norm(ref.domain().length());
  const auto& P = par.particles;
  for (const std::int32_t i : par.owned_indices()) {
    auto it = at.find(P.gid[i]);
    if (it == at.end()) {
      ++c.missing;
      continue;
    }
    const std::size_t j = it->second;
    const Vec3 dx = P.x[i] - ref.particles.x[j];
    c.max_dx = std::max(c.max_dx, norm(dx) / L);
    bool same = dx.x == 0.0 && dx.y == 0.0 && dx.z == 0.0;
    const Vec3 dv = P.v[i] - ref.particles.v[j];
    const Vec3 dw = P.w[i] - ref.particles.w[j];
    c.max_dv = std::max(c.max_dv, norm(dv) / vmax);
    same = same && norm2(dv) == 0.0 && norm2(dw) == 0.0;
    c.differ += !same;
  }
  return c;
}

// Sum over all ranks of the owned particles' masses, added in gid order (exact comparison).
inline double total_mass(const Solver& s) {
  const GatheredParticles g = gather_owned(s, -1);
  std::unordered_map<std::int64_t, double> mass;
  for (const std::int32_t i : s.owned_indices()) mass[s.particles.gid[i]] = s.particles.mass[i];
  std::vector<double> local(g.size(), 0.0), all(g.size(), 0.0);
  for (std::size_t k = 0; k < g.size(); ++k)
    if (auto it = mass.find(g.gid[k]); it != mass.end()) local[k] = it->second;
  MPI_Allreduce(local.data(), all.data(), static_cast<int>(all.size()), MPI_DOUBLE, MPI_SUM,
                s.comm());
  double m = 0.0;
  for (double x : all) m += x;
  return m;
}

inline long summed(const Solver& s, long mine) {
  long all = 0;
  MPI_Allreduce(&mine, &all, 1, MPI_LONG, MPI_SUM, s.comm());
  return all;
}

} // namespace pstac::dem::testcase
