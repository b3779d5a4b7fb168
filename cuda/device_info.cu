#include "cuda_check.hpp"
#include "device_info.hpp"

#include <cstdio>

namespace pstac::cuda {

int device_count() {
  int n = 0;
  if (cudaGetDeviceCount(&n) != cudaSuccess) {
    cudaGetLastError(); // clear the sticky "no device" error
    return 0;
  }
  return n;
}

std::string device_description(int id) {
  cudaDeviceProp p{};
  PSTAC_CUDA_CHECK(cudaGetDeviceProperties(&p, id));
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s (sm_%d%d, %.1f GiB, %d SMs)", p.name, p.major, p.minor,
                p.totalGlobalMem / 1073741824.0, p.multiProcessorCount);
  return buf;
}

int select_device_for_rank(int local_rank) {
  const int n = device_count();
  if (n == 0)
    throw std::runtime_error("backend = cuda was requested but no CUDA device is visible "
                             "(check the driver and CUDA_VISIBLE_DEVICES)");
  const int id = local_rank % n;
  PSTAC_CUDA_CHECK(cudaSetDevice(id));
  return id;
}

std::size_t device_free_bytes() {
  std::size_t free = 0, total = 0;
  PSTAC_CUDA_CHECK(cudaMemGetInfo(&free, &total));
  return free;
}

} // namespace pstac::cuda
