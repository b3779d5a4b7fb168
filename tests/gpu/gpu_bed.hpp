// Test beds shared by the GPU tests: jittered polydisperse lattices with their pair tables.
#pragma once

#include "dem/contact/linear_normal.hpp"
#include "dem/domain.hpp"
#include "dem/materials.hpp"
#include "dem/particles.hpp"
#include "dem/walls.hpp"

#include <cmath>
#include <random>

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

} // namespace pstac::gputest
