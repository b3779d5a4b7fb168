// Kernels of the spatial sort: periodic wrap + cell key, cell ranges, gathers by permutation.
#include "cuda_check.hpp"
#include "kernels.hpp"

namespace pstac::cuda {

namespace {

__device__ int cell_coord(double r, double inv, int n, bool periodic) {
  int c = static_cast<int>(floor(r * inv));
  if (periodic) return ((c % n) + n) % n;
  return c < 0 ? 0 : (c >= n ? n - 1 : c);
}

__global__ void cell_keys_kernel(ParticleView p, dem::Domain domain, GridView g, std::int32_t* keys,
                                 std::int32_t* values) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  // As Solver::remove_lost: wrap along periodic axes, drop what left through the others.
  Vec3 x = p.x[i];
  domain.wrap(x);
  p.x[i] = x;
  values[i] = i;
  if (!domain.inside(x)) {
    keys[i] = g.cells();
    return;
  }
  const Vec3 r = x - g.lo;
  const int cx = cell_coord(r.x, g.inv_size.x, g.n[0], g.periodic[0]);
  const int cy = cell_coord(r.y, g.inv_size.y, g.n[1], g.periodic[1]);
  const int cz = cell_coord(r.z, g.inv_size.z, g.n[2], g.periodic[2]);
  keys[i] = cx + g.n[0] * (cy + g.n[1] * cz);
}

__global__ void cell_ranges_kernel(const std::int32_t* key, int n, int cells, std::int32_t* start,
                                   std::int32_t* end) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const int k = key[i];
  if (k >= cells) return;
  if (i == 0 || key[i - 1] != k) start[k] = i;
  if (i == n - 1 || key[i + 1] != k) end[k] = i + 1;
}

template <class T>
__global__ void gather_kernel(const T* src, T* dst, const std::int32_t* order, int n) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < n) dst[i] = src[order[i]];
}

template <class T>
__global__ void gather_blocks_kernel(const T* src, T* dst, const std::int32_t* order, int n,
                                     int m) {
  const long e = static_cast<long>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (e >= static_cast<long>(n) * m) return;
  const long i = e / m, k = e % m;
  dst[e] = src[static_cast<long>(order[i]) * m + k];
}

} // namespace

void launch_cell_keys(const ParticleView& p, const StepParams& sp, const GridView& g,
                      std::int32_t* keys, std::int32_t* values, cudaStream_t s) {
  if (p.n == 0) return;
  cell_keys_kernel<<<blocks_for(p.n), kBlock, 0, s>>>(p, sp.domain, g, keys, values);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_cell_ranges(const std::int32_t* sorted_keys, int n, int cells, std::int32_t* start,
                        std::int32_t* end, cudaStream_t s) {
  PSTAC_CUDA_CHECK(cudaMemsetAsync(start, 0, sizeof(std::int32_t) * cells, s));
  PSTAC_CUDA_CHECK(cudaMemsetAsync(end, 0, sizeof(std::int32_t) * cells, s));
  if (n == 0) return;
  cell_ranges_kernel<<<blocks_for(n), kBlock, 0, s>>>(sorted_keys, n, cells, start, end);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

template <class T>
void launch_gather(const T* src, T* dst, const std::int32_t* order, int n, cudaStream_t s) {
  if (n == 0) return;
  gather_kernel<<<blocks_for(n), kBlock, 0, s>>>(src, dst, order, n);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

template <class T>
void launch_gather_blocks(const T* src, T* dst, const std::int32_t* order, int n, int m,
                          cudaStream_t s) {
  const long total = static_cast<long>(n) * m;
  if (total == 0) return;
  gather_blocks_kernel<<<static_cast<int>((total + kBlock - 1) / kBlock), kBlock, 0, s>>>(
      src, dst, order, n, m);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

template void launch_gather<std::int64_t>(const std::int64_t*, std::int64_t*, const std::int32_t*,
                                          int, cudaStream_t);
template void launch_gather<std::int32_t>(const std::int32_t*, std::int32_t*, const std::int32_t*,
                                          int, cudaStream_t);
template void launch_gather<std::uint32_t>(const std::uint32_t*, std::uint32_t*,
                                           const std::int32_t*, int, cudaStream_t);
template void launch_gather<double>(const double*, double*, const std::int32_t*, int, cudaStream_t);
template void launch_gather<Vec3>(const Vec3*, Vec3*, const std::int32_t*, int, cudaStream_t);
template void launch_gather_blocks<Vec3>(const Vec3*, Vec3*, const std::int32_t*, int, int,
                                         cudaStream_t);
// Mesh springs (device_dem.cu): kMeshSlots keys and histories per particle.
template void launch_gather_blocks<std::uint64_t>(const std::uint64_t*, std::uint64_t*,
                                                  const std::int32_t*, int, int, cudaStream_t);
template void launch_gather_blocks<dem::ContactHistory>(const dem::ContactHistory*,
                                                        dem::ContactHistory*, const std::int32_t*,
                                                        int, int, cudaStream_t);

} // namespace pstac::cuda
