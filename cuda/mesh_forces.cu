// Particle-mesh contacts on the device: per-step re-posing of moving meshes, candidate
// triangles per particle at each list rebuild, and the force kernel. The filter is
// mesh_filter.hpp's sphere_mesh_contacts_sorted(), the contact geometry and law
// sphere_wall_contact() + contact_force(): the functions MeshBody calls on the CPU.
#include "cuda_check.hpp"
#include "dem/contact/contact_law.hpp"
#include "dem/integrator.hpp"
#include "kernels.hpp"
#include "mesh/mesh_filter.hpp"

namespace pstac::cuda {

namespace {

__global__ void move_vertices_kernel(MeshDeviceView m, const MeshStepState* state, double skin,
                                     DeviceFlags* flags, int step, bool check) {
  if (flags->exceeded_step < step) return; // replayed after the rebuild, as kick_drift
  const int v = blockIdx.x * blockDim.x + threadIdx.x;
  if (v >= m.geo.n_vertices) return;
  const Vec3 x = state->pose.apply(m.ref_vertices[v]); // MeshBody::repose()
  m.vertices[v] = x;
  // MeshSearch::mesh_moved(): a vertex more than skin/2 from where the candidates were built.
  if (check && norm2(x - m.built_vertices[v]) > 0.25 * skin * skin)
    atomicMin(&flags->exceeded_step, step);
}

__global__ void face_normals_kernel(MeshDeviceView m, DeviceFlags* flags, int step) {
  if (flags->exceeded_step < step) return;
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= m.geo.n_triangles) return;
  const int* c = m.geo.triangles + 3 * t;
  m.normals[t] = mesh::unit_face_normal(m.vertices[c[0]], m.vertices[c[1]], m.vertices[c[2]]);
}

__global__ void triangle_boxes_kernel(MeshDeviceView m, Vec3* lo, Vec3* hi) {
  const int t = blockIdx.x * blockDim.x + threadIdx.x;
  if (t >= m.geo.n_triangles) return;
  const int* c = m.geo.triangles + 3 * t;
  const Vec3 a = m.vertices[c[0]], b = m.vertices[c[1]], d = m.vertices[c[2]];
  lo[t] = {fmin(fmin(a.x, b.x), d.x), fmin(fmin(a.y, b.y), d.y), fmin(fmin(a.z, b.z), d.z)};
  hi[t] = {fmax(fmax(a.x, b.x), d.x), fmax(fmax(a.y, b.y), d.y), fmax(fmax(a.z, b.z), d.z)};
}

// MeshSearch's criterion: triangle t is a candidate of particle i when the triangle's box
// grown by radius + skin holds the centre. Every triangle is tested (brute force), by one warp
// per particle: the lanes test 32 consecutive triangles at a time and a ballot places the hits,
// so rows come out in ascending id order as on the CPU. (A thread per particle left a small
// bed's rebuild waiting ~10 ms on a few threads looping over a rough substrate's 20k
// triangles.) `out` null: count only.
__global__ void candidates_kernel(ParticleView p, int nt, const Vec3* lo, const Vec3* hi,
                                  double skin, std::int32_t* count, const std::int32_t* offsets,
                                  std::int32_t* out) {
  // The particle index is the same for the whole warp, so every lane takes the same branches
  // and the full-mask ballot below is safe.
  const int i =
      static_cast<int>((static_cast<long long>(blockIdx.x) * blockDim.x + threadIdx.x) / kWarp);
  const int lane = static_cast<int>(threadIdx.x % kWarp);
  if (i >= p.n) return;
  if (p.flags[i] & dem::kFixed) { // no mesh contacts for fixed particles (MeshBody skips them)
    if (!out && lane == 0) count[i] = 0;
    return;
  }
  const Vec3 x = p.x[i];
  const double reach = p.radius[i] + skin;
  int c = 0;
  std::int32_t* row = out ? out + offsets[i] : nullptr;
  for (int first = 0; first < nt; first += kWarp) {
    const int t = first + lane;
    bool hit = false;
    if (t < nt) {
      const Vec3 l = lo[t], h = hi[t];
      hit = x.x >= l.x - reach && x.x <= h.x + reach && x.y >= l.y - reach && x.y <= h.y + reach &&
            x.z >= l.z - reach && x.z <= h.z + reach;
    }
    const unsigned hits = __ballot_sync(0xffffffffu, hit);
    if (hit && row) row[c + __popc(hits & ((1u << lane) - 1u))] = t;
    c += __popc(hits);
  }
  if (!out && lane == 0) count[i] = c;
}

// mesh::sphere_mesh_contacts_sorted() by one warp: in each pass the lanes test 32 candidates
// at a time (triangle_in_reach, is_local_minimum: the per-candidate work, independent), and
// every lane then keeps that chunk's hits in candidate order from the warp's shared slots, so
// `out` is the same in every lane and the same as the sequential function's (a thread per
// particle left a small bed's step waiting ~150 us on a few threads looping over a rough
// substrate's candidates). Every lane must call it with the same arguments but `lane`.
template <class Out>
__device__ void warp_mesh_contacts(const mesh::MeshView& m, const Vec3& x, double radius,
                                   const int* cand, int n, Out& out, mesh::MeshContact* slots,
                                   int lane) {
  const double tol2 = m.point_tolerance * m.point_tolerance;
  bool wanted[3] = {true, false, false};
  for (int kind = 0; kind < 3; ++kind) {
    if (!wanted[kind]) continue; // the same in every lane (set from ballots below)
    for (int first = 0; first < n; first += kWarp) {
      const int k = first + lane;
      int fk = -1;
      bool hit = false;
      mesh::MeshContact c;
      if (k < n) {
        const int t = cand[k];
        mesh::TriangleClosest cp;
        mesh::MeshFeature feat;
        if (mesh::triangle_in_reach(m, x, radius, t, cp, feat)) {
          fk = static_cast<int>(feat.kind);
          if (fk == kind && mesh::is_local_minimum(m, x, t, cp, feat)) {
            hit = true;
            c = mesh::MeshContact{cp.normal, radius - cp.distance, cp.point, t, feat};
          }
        }
      }
      for (int q = kind + 1; q < 3; ++q)
        if (__any_sync(0xffffffffu, fk == q)) wanted[q] = true;
      unsigned hits = __ballot_sync(0xffffffffu, hit);
      if (hit) slots[lane] = c;
      __syncwarp();
      while (hits) {
        const int j = __ffs(hits) - 1;
        hits &= hits - 1;
        mesh::keep_unless_duplicate(out, slots[j], tol2);
      }
      __syncwarp(); // the slots are read before the next chunk writes them
    }
  }
}

// One warp per particle: the lanes share the contact search (warp_mesh_contacts), lane 0
// evaluates the forces and writes the springs and loads.
template <bool AnyHistory>
__global__ void mesh_forces_kernel(ParticleView p, MeshesView mv, const MeshStepState* states,
                                   const dem::PairParams* pairs, StepParams sp, DeviceFlags* flags,
                                   int step, bool load_out) {
  __shared__ alignas(
      mesh::MeshContact) unsigned char slot_bytes[kBlock * sizeof(mesh::MeshContact)];
  if (flags->exceeded_step <= step) return; // as forces_kernel: the host evaluates again
  // The particle index is the same for the whole warp: every lane takes the same branches up
  // to the contact search, whose ballots need the full warp.
  const int i =
      static_cast<int>((static_cast<long long>(blockIdx.x) * blockDim.x + threadIdx.x) / kWarp);
  const int lane = static_cast<int>(threadIdx.x % kWarp);
  mesh::MeshContact* slots =
      reinterpret_cast<mesh::MeshContact*>(slot_bytes) + (threadIdx.x / kWarp) * kWarp;
  if (i >= p.n) return;
  const bool fixed_i = p.flags[i] & dem::kFixed;
  const Vec3 xi = p.x[i];
  const Vec3 vi = p.v[i];
  const Vec3 wi = sp.read_w ? p.w[i] : Vec3{};
  const double ri = p.radius[i];
  const double mi = p.mass[i];
  const int mat_i = p.material[i];
  // Pairs and walls were summed by forces_kernel; mesh contacts follow in mesh order, as
  // the CPU solver calls its contributors after the walls.
  Vec3 f = p.f[i];
  Vec3 t = sp.rotation ? p.t[i] : Vec3{};
  for (int m = 0; m < mv.n; ++m) {
    const MeshDeviceView& md = mv.m[m];
    const MeshStepState& st = states[m];
    Vec3 fm{}, tm{};
    int found = 0;
    const int c0 = md.cand_offsets[i], c1 = md.cand_offsets[i + 1];
    if (!fixed_i && c1 > c0) {
      mesh::MeshView geo = md.geo;
      geo.point_tolerance = st.point_tolerance;
      mesh::ContactArray<kMeshSlots> out;
      warp_mesh_contacts(geo, xi, ri, md.cand + c0, c1 - c0, out, slots, lane);
      if (lane == 0) { // the forces, springs and loads: lane 0's
        if (out.overflow)
          atomicCAS(&flags->mesh_overflow, 0, 1 + static_cast<int>(p.gid[i] & 0x3fffffff));
        found = out.size();
        const int nm = sp.n_materials;
        const dem::PairParams& pp = pairs[mat_i * nm + md.material];
        if (found > 0 && !pp.defined) {
          atomicCAS(&flags->undefined_pair, 0, 1 + mat_i * nm + md.material);
          found = 0;
        }
        // Springs (MeshContactHistory): a contact keeps the spring of its feature; the one
        // contact of a particle that had one contact on another feature at the last
        // evaluation carries that spring over; any other starts at zero.
        dem::ContactHistory h[kMeshSlots];
        const bool hist = AnyHistory && md.history;
        const int base = i * kMeshSlots;
        const int old = hist ? md.spring_count[i] : 0;
        for (int c = 0; c < found; ++c) {
          h[c] = dem::ContactHistory{};
          if (!hist) continue;
          const std::uint64_t key = mesh::feature_key(out[c].feature);
          int s = -1;
          for (int k = 0; k < old; ++k)
            if (md.spring_key[base + k] == key) s = k;
          if (s < 0 && found == 1 && old == 1) s = 0;
          if (s >= 0) h[c] = md.spring_hist[base + s];
        }
        const Vec3 q = st.torque_point;
        for (int c = 0; c < found; ++c) {
          const mesh::MeshContact& mc = out[c];
          const dem::ContactInput in =
              dem::sphere_wall_contact(mc.normal, mc.overlap, ri, mi, vi, wi,
                                       st.velocity.at(mc.point), st.velocity.omega, sp.dt);
          const dem::ContactOutput o = dem::contact_force(pp, in, h[c]);
          f += o.force;
          t += o.torque_t + o.torque_r;
          // The reaction at the point the particle's torque_t is taken at (MeshBody).
          const Vec3 at = xi - mc.normal * (ri - 0.5 * mc.overlap);
          fm -= o.force;
          tm += cross(at - q, -o.force) - o.torque_r;
        }
        if (hist) {
          for (int c = 0; c < found; ++c) {
            md.spring_key[base + c] = mesh::feature_key(out[c].feature);
            md.spring_hist[base + c] = h[c];
          }
        }
      }
    }
    if (lane == 0) {
      if (AnyHistory && md.history) md.spring_count[i] = found;
      if (load_out) {
        md.force_out[i] = fm;
        md.torque_out[i] = tm;
        md.count_out[i] = found;
      }
    }
    __syncwarp(); // the whole warp enters the next mesh's search together
  }
  if (lane != 0) return;
  p.f[i] = f;
  if (sp.rotation) p.t[i] = t;
}

} // namespace

void launch_move_mesh(const MeshDeviceView& m, const MeshStepState* state, const StepParams& sp,
                      DeviceFlags* flags, int step, bool check, cudaStream_t s) {
  if (m.geo.n_vertices > 0)
    move_vertices_kernel<<<blocks_for(m.geo.n_vertices), kBlock, 0, s>>>(m, state, sp.skin, flags,
                                                                         step, check);
  if (m.geo.n_triangles > 0)
    face_normals_kernel<<<blocks_for(m.geo.n_triangles), kBlock, 0, s>>>(m, flags, step);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_mesh_candidates(const ParticleView& p, const MeshDeviceView& m, const StepParams& sp,
                            Vec3* tri_lo, Vec3* tri_hi, std::int32_t* count,
                            const std::int32_t* offsets, std::int32_t* out, cudaStream_t s) {
  if (p.n == 0) return;
  if (!out && m.geo.n_triangles > 0)
    triangle_boxes_kernel<<<blocks_for(m.geo.n_triangles), kBlock, 0, s>>>(m, tri_lo, tri_hi);
  candidates_kernel<<<blocks_for_warps(p.n), kBlock, 0, s>>>(p, m.geo.n_triangles, tri_lo, tri_hi,
                                                             sp.skin, count, offsets, out);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

void launch_mesh_forces(const ParticleView& p, const MeshesView& mv, const MeshStepState* states,
                        const dem::PairParams* pairs, const StepParams& sp, DeviceFlags* flags,
                        int step, bool load_out, cudaStream_t s) {
  if (p.n == 0 || mv.n == 0) return;
  bool history = false;
  for (int m = 0; m < mv.n; ++m) history = history || mv.m[m].history;
  if (history)
    mesh_forces_kernel<true>
        <<<blocks_for_warps(p.n), kBlock, 0, s>>>(p, mv, states, pairs, sp, flags, step, load_out);
  else
    mesh_forces_kernel<false>
        <<<blocks_for_warps(p.n), kBlock, 0, s>>>(p, mv, states, pairs, sp, flags, step, load_out);
  PSTAC_CUDA_CHECK(cudaGetLastError());
}

} // namespace pstac::cuda
