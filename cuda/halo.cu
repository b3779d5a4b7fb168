// Halo kernels: pack owned particles a neighbour rank needs into a flat buffer, and write a
// received buffer into ghost slots (index lists come from the rank's halo plan).
#include "cuda_check.hpp"
#include "halo.hpp"

namespace pstac::cuda {

namespace {

// Record layout, kHaloWords doubles: gid (bit pattern), x, v, ω, radius, mass, inertia,
// material, flags (small integers, exact in a double).
__global__ void pack_kernel(ParticleView p, const std::int32_t* idx, int count, double* buf) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= count) return;
  const int i = idx[k];
  double* r = buf + static_cast<long>(k) * kHaloRecordWords;
  r[0] = __longlong_as_double(static_cast<long long>(p.gid[i]));
  const Vec3 x = p.x[i], v = p.v[i], w = p.w[i];
  r[1] = x.x, r[2] = x.y, r[3] = x.z;
  r[4] = v.x, r[5] = v.y, r[6] = v.z;
  r[7] = w.x, r[8] = w.y, r[9] = w.z;
  r[10] = p.radius[i];
  r[11] = p.mass[i];
  r[12] = p.inertia[i];
  r[13] = static_cast<double>(p.material[i]);
  r[14] = static_cast<double>(p.flags[i]);
}

__global__ void unpack_kernel(ParticleView p, const double* buf, const std::int32_t* slots,
                              int count) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= count) return;
  const int i = slots[k];
  const double* r = buf + static_cast<long>(k) * kHaloRecordWords;
  p.gid[i] = static_cast<std::int64_t>(__double_as_longlong(r[0]));
  p.x[i] = {r[1], r[2], r[3]};
  p.v[i] = {r[4], r[5], r[6]};
  p.w[i] = {r[7], r[8], r[9]};
  p.f[i] = Vec3{};
  p.t[i] = Vec3{};
  p.radius[i] = r[10];
  p.mass[i] = r[11];
  p.inertia[i] = r[12];
  p.material[i] = static_cast<std::int32_t>(r[13]);
  p.flags[i] = static_cast<std::uint32_t>(r[14]) | dem::kGhost;
}

} // namespace

void launch_pack_halo(const ParticleView& p, const std::int32_t* idx, int count, double* buf,
                      cudaStream_t s) {
  if (count == 0) return;
  pack_kernel<<<blocks_for(count), kBlock, 0, s>>>(p, idx, count, buf);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_unpack_halo(const ParticleView& p, const double* buf, const std::int32_t* slots,
                        int count, cudaStream_t s) {
  if (count == 0) return;
  unpack_kernel<<<blocks_for(count), kBlock, 0, s>>>(p, buf, slots, count);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

} // namespace pstac::cuda
