#include "dem/local_damping.hpp"

#include <cmath>

namespace pstac::dem {

namespace {

// F_k - alpha |F_k| sign(v_k) for each component k.
double damped(double f, double v, double alpha) {
  if (v == 0.0) return f;
  return f - alpha * std::fabs(f) * (v > 0.0 ? 1.0 : -1.0);
}

Vec3 damped(const Vec3& f, const Vec3& v, double alpha) {
  return {damped(f.x, v.x, alpha), damped(f.y, v.y, alpha), damped(f.z, v.z, alpha)};
}

} // namespace

void LocalDamping::add_forces(ParticleStore& p, const std::vector<std::int32_t>& owned,
                              double /*dt*/) {
  if (!(now_ < until_) || alpha_ == 0.0) return;
  for (const std::int32_t i : owned) {
    p.f[i] = damped(p.f[i], p.v[i], alpha_);
    p.t[i] = damped(p.t[i], p.w[i], alpha_);
  }
}

} // namespace pstac::dem
