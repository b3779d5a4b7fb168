// The end of a force kernel for one particle, shared by the pair and the mesh force kernels:
// store its force and torque, then the second half kick with the non-finite check.
#pragma once

#include "dem/integrator.hpp"
#include "device_views.hpp"

namespace pstac::cuda {

__device__ inline void finish_particle(const ParticleView& p, const StepParams& sp,
                                       DeviceFlags* flags, int step, int i, const Vec3& f,
                                       const Vec3& t, const Vec3& vi, const Vec3& wi, double mi,
                                       bool fixed_i, bool kick) {
  p.f[i] = f;
  if (sp.rotation) p.t[i] = t;
  if (!kick || fixed_i) return;
  Vec3 v = vi;
  Vec3 w = wi;
  dem::half_kick(v, w, f, t, mi, sp.rotation ? p.inertia[i] : 1.0, sp.gravity, sp.dt, sp.rotation);
  p.v[i] = v;
  if (sp.rotation) p.w[i] = w;
  if (!isfinite(v.x + v.y + v.z)) {
    atomicCAS(&flags->nonfinite, 0, step + 1);
    flags->nonfinite_gid_lo = static_cast<int>(p.gid[i]);
  }
}

} // namespace pstac::cuda
