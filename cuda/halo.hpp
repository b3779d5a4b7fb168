// Launchers of the halo pack/unpack kernels (internal to cuda/; see DeviceDem::pack_halo).
#pragma once

#include "kernels.hpp"

namespace pstac::cuda {

constexpr int kHaloRecordWords = 15;

void launch_pack_halo(const ParticleView& p, const std::int32_t* idx, int count, double* buf,
                      cudaStream_t s);
// Ghost slots get flag kGhost on top of the sender's flags.
void launch_unpack_halo(const ParticleView& p, const double* buf, const std::int32_t* slots,
                        int count, cudaStream_t s);

} // namespace pstac::cuda
