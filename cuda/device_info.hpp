// Which CUDA devices this process sees, and the choice of one device per MPI rank.
#pragma once

#include <cstddef>
#include <string>

namespace pstac::cuda {

// Number of usable devices (0 when there is no driver or no GPU; never throws).
int device_count();
// "NVIDIA H100 80GB HBM3 (sm_90, 79.1 GiB, 132 SMs)" for device `id`.
std::string device_description(int id);
// Selects device local_rank % device_count() for this rank and returns its id; throws with a
// clear message when no GPU is present.
int select_device_for_rank(int local_rank);
// Free memory on the current device now (cudaMemGetInfo), in bytes.
std::size_t device_free_bytes();

} // namespace pstac::cuda
