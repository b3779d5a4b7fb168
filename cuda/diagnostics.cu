// Diagnostic kernels: contact count of the current list (coordination number for benchmarks).
#include "cuda_check.hpp"
#include "kernels.hpp"

namespace pstac::cuda {

namespace {

__global__ void contacts_kernel(ParticleView p, NeighborView nl, StepParams sp,
                                unsigned long long* out) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  unsigned long long c = 0;
  for (int k = 0; k < nl.count[i]; ++k) {
    const int j = nl.idx[k * nl.stride + i];
    const double rs = p.radius[i] + p.radius[j];
    if (norm2(sp.domain.displacement(p.x[i], p.x[j])) < rs * rs) ++c;
  }
  if (c) atomicAdd(out, c);
}

} // namespace

void launch_count_contacts(const ParticleView& p, const NeighborView& nl, const StepParams& sp,
                           unsigned long long* out, cudaStream_t s) {
  PSTAC_CUDA_CHECK(cudaMemsetAsync(out, 0, sizeof(unsigned long long), s));
  if (p.n == 0) return;
  contacts_kernel<<<blocks_for(p.n), kBlock, 0, s>>>(p, nl, sp, out);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

} // namespace pstac::cuda
