// Measured device-memory bandwidth (a copy kernel), the ceiling benchmarks compare against.
#pragma once

#include <cstddef>

namespace pstac::cuda {

// Copies `bytes` between two device buffers with a 16-byte-per-thread copy kernel, `repeats`
// times after a warm-up, and returns the median rate in bytes/s counting read + write.
double copy_bandwidth(std::size_t bytes, int repeats = 10);

} // namespace pstac::cuda
