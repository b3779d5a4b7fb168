// Kernels of the integrator: half kicks + drift with the on-device displacement check.
//
// The second half kick of a step is deferred to the next step's kick_drift kernel (or to
// finish_kick at the end of a run): the force kernel reads its neighbours' velocities, so a
// thread must not kick its own particle there while another thread may still read it. Both
// half kicks use the step's force, exactly as the CPU solver applies them one after the other.
#include "cuda_check.hpp"
#include "dem/integrator.hpp"
#include "kernels.hpp"

namespace pstac::cuda {

namespace {

// `kicks` half kicks of particle i with its stored force and torque; flags a non-finite
// velocity (a time step too large for the stiffness).
__device__ void half_kicks(const ParticleView& p, const StepParams& sp, DeviceFlags* flags,
                           int step, int i, int kicks, Vec3& v, Vec3& w) {
  const Vec3 f = p.f[i];
  const Vec3 t = sp.rotation ? p.t[i] : Vec3{};
  const double m = p.mass[i], inertia = sp.rotation ? p.inertia[i] : 1.0;
  for (int k = 0; k < kicks; ++k)
    dem::half_kick(v, w, f, t, m, inertia, sp.gravity, sp.dt, sp.rotation);
  if (!isfinite(v.x + v.y + v.z)) {
    atomicCAS(&flags->nonfinite, 0, step + 1);
    flags->nonfinite_gid_lo = static_cast<int>(p.gid[i]);
  }
}

__global__ void kick_drift_kernel(ParticleView p, StepParams sp, const Vec3* x_build,
                                  DeviceFlags* flags, int step, bool check, bool pending) {
  // A step at or after the one that exceeded skin/2 is replayed by the host after a rebuild.
  if (flags->exceeded_step < step) return;
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  if (p.flags[i] & dem::kFixed) return;
  Vec3 v = p.v[i];
  Vec3 w = sp.rotation ? p.w[i] : Vec3{};
  // The previous step's deferred second half kick, then this step's first.
  half_kicks(p, sp, flags, step, i, pending ? 2 : 1, v, w);
  Vec3 x = p.x[i];
  dem::drift(x, v, sp.dt);
  p.v[i] = v;
  if (sp.rotation) p.w[i] = w;
  p.x[i] = x;
  if (check) {
    // Same test as NeighborList::needs_rebuild: minimum image across periodic sides.
    const double limit2 = 0.25 * sp.skin * sp.skin;
    if (norm2(sp.domain.displacement(x, x_build[i])) > limit2)
      atomicMin(&flags->exceeded_step, step);
  }
}

__global__ void finish_kick_kernel(ParticleView p, StepParams sp, DeviceFlags* flags) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  if (p.flags[i] & dem::kFixed) return;
  Vec3 v = p.v[i];
  Vec3 w = sp.rotation ? p.w[i] : Vec3{};
  half_kicks(p, sp, flags, 0, i, 1, v, w);
  p.v[i] = v;
  if (sp.rotation) p.w[i] = w;
}

__global__ void move_walls_kernel(WallView wv, double dt, DeviceFlags* flags, int step) {
  if (flags->exceeded_step < step) return;
  const int w = threadIdx.x;
  if (w < wv.n_walls) wv.walls[w].point += wv.walls[w].velocity * dt;
}

} // namespace

void launch_kick_drift(const ParticleView& p, const StepParams& sp, const Vec3* x_build,
                       DeviceFlags* flags, int step, bool check, bool pending, cudaStream_t s) {
  if (p.n == 0) return;
  kick_drift_kernel<<<blocks_for(p.n), kBlock, 0, s>>>(p, sp, x_build, flags, step, check, pending);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_finish_kick(const ParticleView& p, const StepParams& sp, DeviceFlags* flags,
                        cudaStream_t s) {
  if (p.n == 0) return;
  finish_kick_kernel<<<blocks_for(p.n), kBlock, 0, s>>>(p, sp, flags);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_move_walls(const WallView& wv, const StepParams& sp, DeviceFlags* flags, int step,
                       cudaStream_t s) {
  if (wv.n_walls == 0) return;
  move_walls_kernel<<<1, 32 * ((wv.n_walls + 31) / 32), 0, s>>>(wv, sp.dt, flags, step);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

} // namespace pstac::cuda
