// Plain views of the device arrays (raw pointers + sizes) passed by value to every kernel.
#pragma once

#include "core/vec3.hpp"
#include "dem/contact/contact_types.hpp"
#include "dem/domain.hpp"
#include "dem/particles.hpp" // flag bits (kFixed, kGhost)
#include "dem/walls.hpp"
#include "mesh/mesh_filter.hpp"
#include "mesh/pose.hpp"

#include <cstdint>

namespace pstac::cuda {

// Particle state, structure of arrays. Slots [0, n) are owned (integrated, forces computed);
// slots [n, n_total) are ghosts (copies of another rank's particles, neighbour candidates).
struct ParticleView {
  int n = 0;
  int n_total = 0;
  std::int64_t* gid = nullptr;
  Vec3* x = nullptr;
  Vec3* v = nullptr;
  Vec3* w = nullptr;
  Vec3* f = nullptr;
  Vec3* t = nullptr;
  double* radius = nullptr;
  double* mass = nullptr;
  double* inertia = nullptr;
  std::int32_t* material = nullptr;
  std::uint32_t* flags = nullptr;
};

// Full Verlet list in ELL layout: neighbour k of particle i is idx[k * stride + i], for
// k < count[i], so that a warp reading its k-th neighbours reads consecutive words. Each row
// is ordered by the neighbours' global id: the force sum has one order, as on the CPU.
// History (when a law keeps it) is laid out the same way; bit k of touch[i] says whether
// entry k was in contact after the last force evaluation (entries k >= 64 count as touching),
// so that a pair out of contact costs no history traffic.
struct NeighborView {
  int stride = 0;
  int capacity = 0;
  std::int32_t* count = nullptr;
  std::int32_t* idx = nullptr;
  Vec3* hist_t = nullptr;         // tangential spring ξ (history tangential law)
  Vec3* hist_r = nullptr;         // rolling spring torque (elastic-plastic rolling law)
  std::uint64_t* touch = nullptr; // per particle
};

// Contact history of each particle with each analytic wall: entry i * n_walls + w.
struct WallView {
  int n_walls = 0;
  dem::Wall* walls = nullptr;
  Vec3* hist_t = nullptr;
  Vec3* hist_r = nullptr;
  std::uint32_t* touch = nullptr; // bit w: in contact with wall w after the last evaluation
  Vec3* force_out = nullptr;      // [w * n + i]: -F on wall w by i, written only when asked
};

// Where a rigid mesh is at one step (the host evaluates the motion, a function of time).
struct MeshStepState {
  mesh::Pose pose;              // current vertex = pose.apply(reference vertex)
  mesh::RigidVelocity velocity; // surface velocity of the body
  Vec3 torque_point;            // the torque on the body is taken about this point
  double point_tolerance = 0.0; // of the mesh at this pose (TriMesh::point_tolerance())
};

// Force and torque of the particles ON a mesh during one step, and its contact count.
struct MeshLoad {
  Vec3 force, torque;
  long contacts = 0;
};

// Limits of the device mesh path.
constexpr int kMaxMeshes = 8;
// Contacts of one particle with one mesh after the filter (and so its springs on that mesh).
constexpr int kMeshSlots = 8;

// One mesh on the device: geometry at the current step (vertices and normals rewritten each
// step from the reference for a moving mesh), candidates per owned particle (CSR, ascending
// triangle ids), springs per particle ([i * kMeshSlots + s], keyed by feature), loads.
struct MeshDeviceView {
  mesh::MeshView geo; // current geometry; geo.point_tolerance is replaced by the step's
  const Vec3* ref_vertices = nullptr;
  Vec3* vertices = nullptr; // the same arrays as geo.vertices / geo.normals, writable
  Vec3* normals = nullptr;
  Vec3* built_vertices = nullptr; // at the last candidate build
  int material = 0;
  bool moves = false;
  bool history = false; // some pair with this mesh keeps a spring
  const std::int32_t* cand_offsets = nullptr;
  const std::int32_t* cand = nullptr;
  std::int32_t* spring_count = nullptr;
  std::uint64_t* spring_key = nullptr;
  dem::ContactHistory* spring_hist = nullptr;
  Vec3* force_out = nullptr; // per particle, written only when asked
  Vec3* torque_out = nullptr;
  std::int32_t* count_out = nullptr;
};

// Settings of one step, identical for every particle.
struct StepParams {
  dem::Domain domain;
  Vec3 gravity;
  double dt = 0.0;
  double skin = 0.0;
  int n_materials = 0;
  bool rotation = false;
  bool read_w = false;  // ω is read (rotation on, or a non-zero ω given at upload)
  bool history = false; // some law keeps a tangential spring
  bool rolling_history = false;
  // Every pair uses: 0 any mix of laws; 1 linear + slider; 2 linear + history (no rolling,
  // no cohesion in 1 and 2): selects a force kernel compiled for that set only.
  int laws = 0;
};

// Flags the kernels raise; the host reads them after each batch of steps.
struct DeviceFlags {
  int exceeded_step;    // first step at which a particle moved more than skin/2 (or INT_MAX)
  int nonfinite_gid_lo; // low word of a gid with a non-finite velocity (valid if nonfinite)
  int nonfinite;        // step number + 1 of a non-finite velocity, 0 if none
  int undefined_pair;   // 1 + mi * n_materials + mj of a pair used but not defined, 0 if none
  int mesh_overflow;    // 1 + gid low word of a particle with > kMeshSlots contacts on a mesh
};

} // namespace pstac::cuda
