// Copy kernel and its timing (cudaEvents, median of repeats).
#include "bandwidth.hpp"
#include "cuda_check.hpp"
#include "device_buffer.hpp"

#include <algorithm>
#include <vector>

namespace pstac::cuda {

namespace {

__global__ void copy_kernel(const double2* __restrict__ src, double2* __restrict__ dst,
                            std::size_t n) {
  const std::size_t stride = static_cast<std::size_t>(gridDim.x) * blockDim.x;
  for (std::size_t i = static_cast<std::size_t>(blockIdx.x) * blockDim.x + threadIdx.x; i < n;
       i += stride)
    dst[i] = src[i];
}

__global__ void fill_kernel(double2* a, std::size_t n) {
  const std::size_t i = static_cast<std::size_t>(blockIdx.x) * blockDim.x + threadIdx.x;
  if (i < n) a[i] = make_double2(0.5 * i, 1.0 + i); // not zeros: see METHOD.md
}

} // namespace

double copy_bandwidth(std::size_t bytes, int repeats) {
  const std::size_t n = bytes / sizeof(double2);
  DeviceBuffer<double2> a(n), b(n);
  fill_kernel<<<static_cast<unsigned>((n + 255) / 256), 256>>>(a.data(), n);
  PSTAC_CUDA_CHECK(cudaGetLastError());
  int sms = 0;
  PSTAC_CUDA_CHECK(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, 0));
  const unsigned grid = static_cast<unsigned>(sms) * 8;
  cudaEvent_t e0, e1;
  PSTAC_CUDA_CHECK(cudaEventCreate(&e0));
  PSTAC_CUDA_CHECK(cudaEventCreate(&e1));
  copy_kernel<<<grid, 256>>>(a.data(), b.data(), n);
  PSTAC_CUDA_CHECK(cudaGetLastError());
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    PSTAC_CUDA_CHECK(cudaEventRecord(e0));
    copy_kernel<<<grid, 256>>>(r % 2 ? b.data() : a.data(), r % 2 ? a.data() : b.data(), n);
    PSTAC_CUDA_CHECK(cudaGetLastError());
    PSTAC_CUDA_CHECK(cudaEventRecord(e1));
    PSTAC_CUDA_CHECK(cudaEventSynchronize(e1));
    float ms = 0;
    PSTAC_CUDA_CHECK(cudaEventElapsedTime(&ms, e0, e1));
    rates.push_back(2.0 * n * sizeof(double2) / (ms * 1e-3));
  }
  PSTAC_CUDA_CHECK(cudaEventDestroy(e0));
  PSTAC_CUDA_CHECK(cudaEventDestroy(e1));
  std::sort(rates.begin(), rates.end());
  return rates[rates.size() / 2];
}

} // namespace pstac::cuda
