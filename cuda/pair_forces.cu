// Force kernel: one thread per owned particle sums its pair contacts (full list, rows in gid
// order: no atomics, one summation order) and its wall contacts. It does not kick: other
// threads read this particle's velocity (integrate.cu does the deferred second half kick).
#include "cuda_check.hpp"
#include "dem/contact/contact_law.hpp"
#include "dem/integrator.hpp"
#include "kernels.hpp"

#include <cstring>
#include <stdexcept>

namespace pstac::cuda {

namespace {

// PairParams has default member initialisers, which __constant__ variables may not run:
// keep raw, aligned bytes and view them as the struct.
__constant__ alignas(8) unsigned char c_pairs_raw[kMaxPairs * sizeof(dem::PairParams)];

__device__ const dem::PairParams& pair_params(int k) {
  return reinterpret_cast<const dem::PairParams*>(c_pairs_raw)[k];
}

// Law sets the force kernel is compiled for. With a fixed set, the pair's law enums are
// overwritten by constants in a local copy, so the compiler drops the other laws' branches
// of contact_force() (fewer registers); the physics is still contact_force() itself.
enum class Laws { Any, LinearSlider, LinearHistory };

template <Laws L> __device__ dem::PairParams specialise(const dem::PairParams& in) {
  dem::PairParams p = in;
  if constexpr (L != Laws::Any) {
    p.normal = dem::NormalLaw::Linear;
    p.tangential =
        L == Laws::LinearSlider ? dem::TangentialLaw::Slider : dem::TangentialLaw::History;
    p.rolling = dem::RollingLaw::None;
    p.cohesion = dem::CohesionLaw::None;
  }
  return p;
}

__device__ bool touched(std::uint64_t mask, int k) {
  return k >= 64 || ((mask >> k) & 1u);
}

template <bool History, Laws L>
__global__ void forces_kernel(ParticleView p, NeighborView nl, WallView wv, StepParams sp,
                              DeviceFlags* flags, int step, bool wall_out) {
  if (flags->exceeded_step <= step) return;
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  const Vec3 xi = p.x[i];
  const Vec3 vi = p.v[i];
  const Vec3 wi = sp.read_w ? p.w[i] : Vec3{};
  const double ri = p.radius[i];
  const double mi = p.mass[i];
  const int mat_i = p.material[i];
  const bool fixed_i = p.flags[i] & dem::kFixed;
  const int nm = sp.n_materials;
  const int cnt = nl.count[i];
  const std::uint64_t touch_old = History ? nl.touch[i] : 0;
  std::uint64_t touch_new = 0;
  Vec3 f{}, t{};
  for (int k = 0; k < cnt; ++k) {
    const int e = k * nl.stride + i;
    const int j = nl.idx[e];
    const Vec3 dx = sp.domain.displacement(xi, p.x[j]);
    const double rj = p.radius[j];
    const double rs = ri + rj;
    const double d2 = norm2(dx);
    if (d2 >= rs * rs) {
      // The contact ended: its history must start from zero if it touches again.
      if (History && touched(touch_old, k)) {
        nl.hist_t[e] = Vec3{};
        if (sp.rolling_history) nl.hist_r[e] = Vec3{};
      }
      continue;
    }
    if (fixed_i && (p.flags[j] & dem::kFixed)) continue;
    const int mat_j = p.material[j];
    const dem::PairParams pp = specialise<L>(pair_params(mat_i * nm + mat_j));
    if (!pp.defined) {
      atomicCAS(&flags->undefined_pair, 0, 1 + mat_i * nm + mat_j);
      continue;
    }
    const double dist = sqrt(d2);
    const Vec3 wj = sp.read_w ? p.w[j] : Vec3{};
    const dem::ContactInput c =
        dem::sphere_sphere_contact(dx, dist, ri, rj, mi, p.mass[j], vi, p.v[j], wi, wj, sp.dt);
    dem::ContactHistory h{};
    if (History && touched(touch_old, k)) {
      h.tangential = nl.hist_t[e];
      if (sp.rolling_history) h.rolling = nl.hist_r[e];
    }
    const dem::ContactOutput out = dem::contact_force(pp, c, h);
    if (History) {
      nl.hist_t[e] = h.tangential;
      if (sp.rolling_history) nl.hist_r[e] = h.rolling;
      if (k < 64) touch_new |= std::uint64_t{1} << k;
    }
    f += out.force;
    t += out.torque_t + out.torque_r;
  }
  if (History) nl.touch[i] = touch_new;

  if (wv.n_walls > 0) {
    const std::uint32_t wt_old = History ? wv.touch[i] : 0;
    std::uint32_t wt_new = 0;
    for (int w = 0; w < wv.n_walls; ++w) {
      const dem::Wall& wall = wv.walls[w];
      const int e = i * wv.n_walls + w;
      dem::WallContact wc;
      const bool hit = !fixed_i && dem::wall_contact(wall, xi, ri, wc);
      Vec3 fw{};
      if (!hit) {
        if (History && ((wt_old >> w) & 1u)) {
          wv.hist_t[e] = Vec3{};
          if (sp.rolling_history) wv.hist_r[e] = Vec3{};
        }
      } else {
        const dem::PairParams pp = specialise<L>(pair_params(mat_i * nm + wall.material));
        if (!pp.defined) {
          atomicCAS(&flags->undefined_pair, 0, 1 + mat_i * nm + wall.material);
        } else {
          const Vec3 w_wall = wall.axis * wall.omega;
          const dem::ContactInput c = dem::sphere_wall_contact(wc.n, wc.overlap, ri, mi, vi, wi,
                                                               wc.v_surface, w_wall, sp.dt);
          dem::ContactHistory h{};
          if (History && ((wt_old >> w) & 1u)) {
            h.tangential = wv.hist_t[e];
            if (sp.rolling_history) h.rolling = wv.hist_r[e];
          }
          const dem::ContactOutput out = dem::contact_force(pp, c, h);
          if (History) {
            wv.hist_t[e] = h.tangential;
            if (sp.rolling_history) wv.hist_r[e] = h.rolling;
            wt_new |= 1u << w;
          }
          f += out.force;
          t += out.torque_t + out.torque_r;
          fw = -out.force;
        }
      }
      if (wall_out) wv.force_out[w * p.n + i] = fw;
    }
    if (History) wv.touch[i] = wt_new;
  }

  p.f[i] = f;
  if (sp.rotation) p.t[i] = t;
}

} // namespace

void set_pair_table(const dem::PairParams* pairs, int count) {
  if (count > kMaxPairs)
    throw std::runtime_error("the CUDA backend supports at most " + std::to_string(kMaxPairs) +
                             " material pairs (8 materials); this run has " +
                             std::to_string(count));
  PSTAC_CUDA_CHECK(cudaMemcpyToSymbol(c_pairs_raw, pairs, sizeof(dem::PairParams) * count));
  // From pageable memory the copy may still be in flight, and the engines' non-blocking
  // streams do not wait for it.
  PSTAC_CUDA_CHECK(cudaDeviceSynchronize());
}

void launch_forces(const ParticleView& p, const NeighborView& nl, const WallView& wv,
                   const StepParams& sp, DeviceFlags* flags, int step, bool wall_out,
                   cudaStream_t s) {
  if (p.n == 0) return;
  const int g = blocks_for(p.n);
  if (sp.laws == 1)
    forces_kernel<false, Laws::LinearSlider>
        <<<g, kBlock, 0, s>>>(p, nl, wv, sp, flags, step, wall_out);
  else if (sp.laws == 2)
    forces_kernel<true, Laws::LinearHistory>
        <<<g, kBlock, 0, s>>>(p, nl, wv, sp, flags, step, wall_out);
  else if (sp.history)
    forces_kernel<true, Laws::Any><<<g, kBlock, 0, s>>>(p, nl, wv, sp, flags, step, wall_out);
  else
    forces_kernel<false, Laws::Any><<<g, kBlock, 0, s>>>(p, nl, wv, sp, flags, step, wall_out);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

} // namespace pstac::cuda
