// MeshBody: a rigid triangle mesh moving by a Motion that owned particles collide with.
#pragma once

#include "dem/force_contributor.hpp"
#include "dem/materials.hpp"
#include "mesh/archard_wear.hpp"
#include "mesh/mesh_contacts.hpp"
#include "mesh/mesh_history.hpp"
#include "mesh/mesh_search.hpp"
#include "mesh/motion.hpp"
#include "mesh/tri_mesh.hpp"

#include <limits>
#include <memory>
#include <mpi.h>
#include <string>
#include <vector>

namespace pstac::mesh {

// Meshes are replicated: every rank holds the whole mesh and moves it identically; each rank
// computes the contacts of the particles it owns. Per contact: sphere_mesh_contacts() on the
// particle's candidate triangles, sphere_wall_contact() with the mesh's surface velocity at the
// contact point, contact_force() with the (particle material, mesh material) pair.
class MeshBody : public dem::ForceContributor {
public:
  // `reference` is the mesh at t = 0 (already placed); `skin` the solver's Verlet skin (m);
  // `comm` the solver's communicator (force-controlled motions sum the load over it).
  MeshBody(std::string name, TriMesh reference, int material, std::unique_ptr<Motion> motion,
           const dem::MaterialTable& materials, double skin, MPI_Comm comm);

  // Torque point in reference coordinates; it moves with the body. Default: the motion's
  // pivot (axis origin), so a blade's axial torque is the torque about its own axis.
  void set_torque_point(const Vec3& reference_point) { torque_point_ref_ = reference_point; }

  // From time t on the body touches nothing (a mould taken off a finished sample); it stays
  // where it is in the snapshots. Honoured by the CPU backend.
  void retire_at(double t) { retire_time_ = t; }
  // Before time t the body touches nothing (a guide put in place once a mould is gone).
  void activate_at(double t) { active_from_ = t; }
  bool retired() const { return retired_; }

  // Archard wear of the body's triangles from now on: each contact adds k F_n |v_t| dt / H to
  // the triangle that produced it (the surface stays where it is; the wear is recorded).
  void enable_wear(const ArchardParams& p) { wear_params_ = p; }
  // Collective: the volume worn off each triangle so far, summed over the ranks (m³).
  std::vector<double> wear_volume(MPI_Comm comm) const;
  // Collective: moves the surface by the wear not applied yet. Each triangle's worn volume over
  // its area is a depth; each vertex moves against its area-weighted normal by its triangles'
  // worn volume over their area (a uniformly worn face recedes by its depth, and the volume
  // the surface sweeps is the worn one to first order). The same on every rank (the mesh is
  // replicated). Returns the largest vertex displacement (m).
  double move_worn_vertices(MPI_Comm comm);

  std::string name() const override { return name_; }
  void advance(double t, double dt) override;
  // advance() without re-posing the host copy of the mesh: an engine that moves its own copy
  // (the GPU backend) needs only the pose each step. sync_geometry() re-poses the host copy
  // (mesh()) once the host needs it again; posed_point_tolerance() is the tolerance the mesh
  // has at the current pose (mesh().point_tolerance() after the sync), without its normals.
  void advance_pose(double t, double dt);
  void sync_geometry();
  double posed_point_tolerance();
  void on_rebuild(const dem::ParticleStore& p) override;
  void add_forces(dem::ParticleStore& p, const std::vector<std::int32_t>& owned,
                  double dt) override;
  void reduce(MPI_Comm comm) override;
  void take_particle_state(const std::unordered_set<std::int64_t>& leaving,
                           std::unordered_map<std::int64_t, std::vector<double>>& out) override {
    history_.take(leaving, out);
  }
  void put_particle_state(std::int64_t gid, std::span<const double> words) override {
    history_.put(gid, words);
  }
  void restart_at(double t, double dt) override;

  const TriMesh& mesh() const { return current_; } // current pose
  const TriMesh& reference() const { return reference_; }
  const Motion& motion() const { return *motion_; }
  int material() const { return material_; }
  // Force and torque of the particles ON the body during the last step: this rank's part,
  // and after reduce() the sum over ranks.
  const Vec3& local_force() const { return local_force_; }
  const Vec3& local_torque() const { return local_torque_; } // this rank's part, last step
  const Vec3& force() const { return total_force_; }
  const Vec3& torque() const { return total_torque_; }
  Vec3 torque_point() const { return motion_->pose().apply(torque_point_ref_); }
  const Vec3& torque_point_reference() const { return torque_point_ref_; }
  // The load of the last step when another engine (the GPU backend) stepped the particles:
  // sets what local_force(), local_torque() and contact_count() report (reduce() sums it).
  void set_step_load(const Vec3& force, const Vec3& torque, std::size_t contacts) {
    local_force_ = force;
    local_torque_ = torque;
    contacts_ = contacts;
  }
  // A load from outside the particles (a fluid's force, and its torque about torque_point()),
  // the same on every rank, added to theirs in what a force-controlled motion feels from now
  // on; force() and torque() stay the particles' alone.
  void set_external_load(const Vec3& force, const Vec3& torque) {
    external_.force = force;
    external_.torque = torque;
  }
  const Load& external_load() const { return external_; }
  long search_builds() const { return search_.builds(); }
  std::size_t contact_count() const { return contacts_; } // this rank, last step
  std::size_t stored_springs() const { return history_.size(); }

private:
  void place_vertices(); // moved_ = the reference vertices at the current pose
  void repose();
  void ensure_lists(const dem::ParticleStore& p, const std::vector<std::int32_t>& owned);
  const dem::PairParams& pair_for(int particle_material) const;

  std::string name_;
  TriMesh reference_, current_;
  int material_;
  std::unique_ptr<Motion> motion_;
  dem::MaterialTable materials_;
  double skin_;
  MPI_Comm comm_;
  bool need_history_ = false;
  Vec3 torque_point_ref_;
  MeshSearch search_;
  MeshContactHistory history_;
  std::vector<Vec3> moved_;
  std::vector<MeshContact> found_;
  std::vector<dem::ContactHistory*> springs_;
  Vec3 local_force_, local_torque_, total_force_, total_torque_;
  Load external_; // its point unused: torque_point() at the time it acts
  std::size_t contacts_ = 0;
  double retire_time_ = std::numeric_limits<double>::infinity();
  double active_from_ = -std::numeric_limits<double>::infinity();
  ArchardParams wear_params_;
  std::vector<double> wear_;         // this rank's worn volume per triangle (empty until worn)
  std::vector<double> wear_applied_; // the ranks' total already moved into the vertices
  bool retired_ = false;
  bool geometry_stale_ = false; // the motion moved on since the last repose()
};

} // namespace pstac::mesh
