// PSTAC_HD marks functions compiled for both host and device (physics is written once).
#pragma once

#if defined(__CUDACC__)
#define PSTAC_HD __host__ __device__ __forceinline__
#define PSTAC_HD_ALWAYS_INLINE __host__ __device__ __forceinline__
#else
#define PSTAC_HD inline
// For the large functions the force loops call per contact: inlined into the loop, their
// inputs and outputs stay in registers instead of going through memory.
#define PSTAC_HD_ALWAYS_INLINE inline __attribute__((always_inline))
#endif
