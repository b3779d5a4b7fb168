// Kernels of the Verlet list: count and fill full rows from the cell ranges (rows ordered by
// gid), and carry contact history over from the previous list by a merge on gid.
#include "cuda_check.hpp"
#include "kernels.hpp"

namespace pstac::cuda {

namespace {

// The distinct cell coordinates next to c along one axis (1 to 3 of them): an axis only one
// or two cells long must not visit a cell twice, and a closed axis has no cell beyond its end.
struct AxisCells {
  int c[3];
  int count = 0;
};

__device__ AxisCells axis_cells(int c, int n, bool periodic) {
  AxisCells a;
  for (int d = -1; d <= 1; ++d) {
    int v = c + d;
    if (v < 0 || v >= n) {
      if (!periodic) continue;
      v = (v + n) % n;
    }
    bool dup = false;
    for (int s = 0; s < a.count; ++s) dup = dup || a.c[s] == v;
    if (!dup) a.c[a.count++] = v;
  }
  return a;
}

__device__ int coord(double r, double inv, int n, bool periodic) {
  int c = static_cast<int>(floor(r * inv));
  if (periodic) return ((c % n) + n) % n;
  return c < 0 ? 0 : (c >= n ? n - 1 : c);
}

// Calls fn(j) for every particle j != i within (r_i + skin) + r_j of particle i, in cell
// order (the same cut as NeighborList::build).
template <class Fn>
__device__ void for_each_neighbor(const ParticleView& p, const StepParams& sp, const GridView& g,
                                  const std::int32_t* start, const std::int32_t* end, int i,
                                  Fn&& fn) {
  const Vec3 xi = p.x[i];
  const double ri = p.radius[i] + sp.skin;
  const Vec3 r = xi - g.lo;
  const AxisCells ax =
      axis_cells(coord(r.x, g.inv_size.x, g.n[0], g.periodic[0]), g.n[0], g.periodic[0]);
  const AxisCells ay =
      axis_cells(coord(r.y, g.inv_size.y, g.n[1], g.periodic[1]), g.n[1], g.periodic[1]);
  const AxisCells az =
      axis_cells(coord(r.z, g.inv_size.z, g.n[2], g.periodic[2]), g.n[2], g.periodic[2]);
  for (int a = 0; a < az.count; ++a)
    for (int b = 0; b < ay.count; ++b)
      for (int c = 0; c < ax.count; ++c) {
        const int cell = ax.c[c] + g.n[0] * (ay.c[b] + g.n[1] * az.c[a]);
        for (int j = start[cell]; j < end[cell]; ++j) {
          if (j == i) continue;
          const double cut = ri + p.radius[j];
          if (norm2(sp.domain.displacement(xi, p.x[j])) < cut * cut) fn(j);
        }
      }
}

__global__ void count_kernel(ParticleView p, StepParams sp, GridView g, const std::int32_t* start,
                             const std::int32_t* end, std::int32_t* count) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  int c = 0;
  for_each_neighbor(p, sp, g, start, end, i, [&](int) { ++c; });
  count[i] = c;
}

__global__ void fill_kernel(ParticleView p, StepParams sp, GridView g, const std::int32_t* start,
                            const std::int32_t* end, NeighborView nl) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= p.n) return;
  int c = 0;
  for_each_neighbor(p, sp, g, start, end, i, [&](int j) { nl.idx[(c++) * nl.stride + i] = j; });
  // Insertion sort of the row by gid (rows hold tens of entries; this runs at rebuilds only).
  for (int a = 1; a < c; ++a) {
    const int ja = nl.idx[a * nl.stride + i];
    const std::int64_t ga = p.gid[ja];
    int b = a - 1;
    while (b >= 0 && p.gid[nl.idx[b * nl.stride + i]] > ga) {
      nl.idx[(b + 1) * nl.stride + i] = nl.idx[b * nl.stride + i];
      --b;
    }
    nl.idx[(b + 1) * nl.stride + i] = ja;
  }
}

__device__ bool touched(std::uint64_t mask, int k) {
  return k >= 64 || ((mask >> k) & 1u);
}

__global__ void remap_kernel(NeighborView on, const std::int64_t* old_gid, NeighborView nn,
                             const std::int64_t* new_gid, const std::int32_t* order, int n,
                             bool rolling) {
  const int i = blockIdx.x * blockDim.x + threadIdx.x;
  if (i >= n) return;
  const int o = order[i];
  const int oc = on.count[o];
  const std::uint64_t otouch = on.touch[o];
  const int nc = nn.count[i];
  std::uint64_t ntouch = 0;
  int a = 0;
  for (int k = 0; k < nc; ++k) {
    const int e = k * nn.stride + i;
    const std::int64_t gk = new_gid[nn.idx[e]];
    while (a < oc && old_gid[on.idx[a * on.stride + o]] < gk) ++a;
    const bool carry = a < oc && old_gid[on.idx[a * on.stride + o]] == gk && touched(otouch, a);
    if (carry) {
      nn.hist_t[e] = on.hist_t[a * on.stride + o];
      if (rolling) nn.hist_r[e] = on.hist_r[a * on.stride + o];
      if (k < 64) ntouch |= std::uint64_t{1} << k;
    } else if (k >= 64) {
      // Entries past the mask are always read: give them a zero history.
      nn.hist_t[e] = Vec3{};
      if (rolling) nn.hist_r[e] = Vec3{};
    }
  }
  nn.touch[i] = ntouch;
}

} // namespace

void launch_neighbor_count(const ParticleView& p, const StepParams& sp, const GridView& g,
                           const std::int32_t* cell_start, const std::int32_t* cell_end,
                           std::int32_t* count, cudaStream_t s) {
  if (p.n == 0) return;
  count_kernel<<<blocks_for(p.n), kBlock, 0, s>>>(p, sp, g, cell_start, cell_end, count);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_neighbor_fill(const ParticleView& p, const StepParams& sp, const GridView& g,
                          const std::int32_t* cell_start, const std::int32_t* cell_end,
                          const NeighborView& nl, cudaStream_t s) {
  if (p.n == 0) return;
  fill_kernel<<<blocks_for(p.n), kBlock, 0, s>>>(p, sp, g, cell_start, cell_end, nl);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_history_remap(const NeighborView& old_nl, const std::int64_t* old_gid,
                          const NeighborView& new_nl, const std::int64_t* new_gid,
                          const std::int32_t* order, int n, bool rolling, cudaStream_t s) {
  if (n == 0) return;
  remap_kernel<<<blocks_for(n), kBlock, 0, s>>>(old_nl, old_gid, new_nl, new_gid, order, n,
                                                rolling);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

} // namespace pstac::cuda
