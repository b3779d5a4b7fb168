// Kernels of the integrator: first half kick + drift with the on-device displacement check.
#include "cuda_check.hpp"
#include "dem/integrator.hpp"
#include "kernels.hpp"

namespace pstac::cuda {

namespace {

__global__ void kick_drift_kernel(ParticleView p, StepParams sp, const Vec3* x_build,
                                  DeviceFlags* flags, int step, bool check) {
  // A step at or after the one that exceeded skin/2 is replayed by the host after a rebuild.
  if (flags->exceeded_step < step) return;
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  if (p.flags[i] & dem::kFixed) return;
  Vec3 v = p.v[i];
  Vec3 w = sp.rotation ? p.w[i] : Vec3{};
  const Vec3 t = sp.rotation ? p.t[i] : Vec3{};
  dem::half_kick(v, w, p.f[i], t, p.mass[i], sp.rotation ? p.inertia[i] : 1.0, sp.gravity, sp.dt,
                 sp.rotation);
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

__global__ void move_walls_kernel(WallView wv, double dt, DeviceFlags* flags, int step) {
  if (flags->exceeded_step < step) return;
  const int w = threadIdx.x;
  if (w < wv.n_walls) wv.walls[w].point += wv.walls[w].velocity * dt;
}

} // namespace

void launch_kick_drift(const ParticleView& p, const StepParams& sp, const Vec3* x_build,
                       DeviceFlags* flags, int step, bool check, cudaStream_t s) {
  if (p.n == 0) return;
  kick_drift_kernel<<<blocks_for(p.n), kBlock, 0, s>>>(p, sp, x_build, flags, step, check);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_move_walls(const WallView& wv, const StepParams& sp, DeviceFlags* flags, int step,
                       cudaStream_t s) {
  if (wv.n_walls == 0) return;
  move_walls_kernel<<<1, 32 * ((wv.n_walls + 31) / 32), 0, s>>>(wv, sp.dt, flags, step);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

} // namespace pstac::cuda
