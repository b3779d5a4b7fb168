// Bond kernels: one thread per bond evaluates the shared bond laws into per-bond forces, then
// one thread per particle sums its bonds' forces in (lo, hi) order (no atomics: one summation
// order), the device side of dem::BondSet::add_forces().
#include "bond_kernels.hpp"
#include "cuda_check.hpp"

namespace pstac::cuda {

namespace {

__global__ void bond_force_kernel(ParticleView p, BondView b, StepParams sp, DeviceFlags* flags,
                                  int step, long long step_no) {
  if (flags->exceeded_step <= step) return;
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= b.n) return;
  b.force[k] = b.torque_lo[k] = b.torque_hi[k] = Vec3{};
  if (b.status[k] != kBondIntact) return;
  const int i = b.end_lo[k], j = b.end_hi[k];
  const Vec3 dx = sp.domain.displacement(p.x[i], p.x[j]);
  const dem::BondEnds e{dx, p.v[i] - p.v[j], p.w[i], p.w[j], p.radius[i], p.radius[j]};
  dem::BondState st = b.state[k];
  const dem::BondForce f =
      b.parallel ? dem::parallel_bond_force(st, b.pb, e, sp.dt) : dem::bond_force(st, e, sp.dt);
  b.state[k] = st;
  if (f.broken) {
    b.status[k] = f.by_tension ? kBondTension : kBondShear;
    b.break_step[k] = step_no;
    b.break_x[k] = p.x[i] - dx * (p.radius[i] / (p.radius[i] + p.radius[j]));
    return;
  }
  b.force[k] = f.force;
  b.torque_lo[k] = f.torque_i;
  b.torque_hi[k] = f.torque_j;
}

__global__ void bond_gather_kernel(ParticleView p, BondView b, StepParams sp, DeviceFlags* flags,
                                   int step) {
  if (flags->exceeded_step <= step) return;
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  const int q0 = b.inc_start[i], q1 = b.inc_end[i];
  if (q0 == q1) return;
  Vec3 f = p.f[i], t = p.t[i];
  for (int q = q0; q < q1; ++q) {
    const int v = b.inc[q], k = v >> 1;
    if (v & 1) {
      f -= b.force[k];
      t += b.torque_hi[k];
    } else {
      f += b.force[k];
      t += b.torque_lo[k];
    }
  }
  p.f[i] = f;
  if (sp.rotation) p.t[i] = t;
}

__global__ void inverse_order_kernel(const std::int32_t* order, int valid, std::int32_t* inv) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i < valid) inv[order[i]] = i;
}

__global__ void bond_remap_kernel(BondView b, const std::int32_t* new_of_old) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= b.n || b.end_lo[k] < 0 || b.end_hi[k] < 0) return; // lost at an earlier rebuild
  const int lo = new_of_old[b.end_lo[k]], hi = new_of_old[b.end_hi[k]];
  b.end_lo[k] = lo;
  b.end_hi[k] = hi;
  if ((lo < 0 || hi < 0) && b.status[k] == kBondIntact) b.status[k] = kBondLost;
}

__global__ void incidence_keys_kernel(BondView b, int n, std::int32_t* keys, std::int32_t* values) {
  const int k = blockIdx.x * blockDim.x + threadIdx.x;
  if (k >= b.n) return;
  const bool intact = b.status[k] == kBondIntact;
  keys[2 * k] = intact ? b.end_lo[k] : n;
  keys[2 * k + 1] = intact ? b.end_hi[k] : n;
  values[2 * k] = 2 * k;
  values[2 * k + 1] = 2 * k + 1;
}

} // namespace

void launch_bond_forces(const ParticleView& p, const BondView& b, const StepParams& sp,
                        DeviceFlags* flags, int step, long long step_no, cudaStream_t s) {
  if (b.n == 0 || p.n == 0) return;
  bond_force_kernel<<<blocks_for(b.n), kBlock, 0, s>>>(p, b, sp, flags, step, step_no);
  PSTAC_CUDA_CHECK(cudaGetLastError());
  bond_gather_kernel<<<blocks_for(p.n), kBlock, 0, s>>>(p, b, sp, flags, step);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_bond_remap(const BondView& b, const std::int32_t* order, int valid, int old_n,
                       std::int32_t* new_of_old, cudaStream_t s) {
  if (b.n == 0) return;
  // -1 (all bits set) for every old slot, then the kept ones' new slots.
  PSTAC_CUDA_CHECK(cudaMemsetAsync(new_of_old, 0xff, sizeof(std::int32_t) * old_n, s));
  if (valid > 0) {
    inverse_order_kernel<<<blocks_for(valid), kBlock, 0, s>>>(order, valid, new_of_old);
    PSTAC_CUDA_CHECK(cudaGetLastError());
  }
  bond_remap_kernel<<<blocks_for(b.n), kBlock, 0, s>>>(b, new_of_old);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_bond_incidence_keys(const BondView& b, int n, std::int32_t* keys, std::int32_t* values,
                                cudaStream_t s) {
  if (b.n == 0) return;
  incidence_keys_kernel<<<blocks_for(b.n), kBlock, 0, s>>>(b, n, keys, values);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

} // namespace pstac::cuda
