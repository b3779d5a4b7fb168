// ImmersedMeshes: a coupled run's DEM meshes seen by the fluid (resolved coupling, direct forcing).
#pragma once

#include "cfd/flow_solver.hpp"
#include "core/config/config.hpp"
#include "dem/solver.hpp"
#include "mesh/mesh_body.hpp"

#include <string>
#include <vector>

namespace pstac::coupling {

// The meshes [coupling] immersed names: each becomes an immersed body of the fluid with markers
// on its triangles ([coupling] marker_spacing cell widths apart, cfd/immersed_body.hpp), moved
// by the mesh's own motion (the DEM's: the markers follow its pose and rates, never a motion of
// their own). The fluid forces itself to the surface's velocity there (the particles see the
// mesh as before), and the fluid's load of each fluid step, force and torque, acts on the mesh
// during the DEM steps that follow (set_external_load: a force-controlled motion, a drill bit's
// weight on bit or a torque-driven spin, feels it beside the particles'). Explicit, one fluid
// step behind; the fluid inside a closed mesh is not part of its load, so a mesh that moves
// should be heavier than the fluid its markers force (see docs/coupling.md).
class ImmersedMeshes {
public:
  // Finds the named meshes among the solver's bodies (a clear error naming [coupling] immersed
  // otherwise) and hands their bodies to `flow`. Collective (the same on every rank).
  ImmersedMeshes(const config::Config& cfg, dem::Solver& solver, cfd::FlowSolver& flow);

  bool empty() const { return meshes_.empty(); }
  // Before a fluid step: the markers at the meshes' current poses and rates.
  void before_fluid_step(cfd::FlowSolver& flow) const;
  // After it: its loads (N, N m about each mesh's torque point) on the meshes.
  void after_fluid_step(const cfd::FlowSolver& flow, double density);

  const std::vector<mesh::MeshBody*>& meshes() const { return meshes_; }
  const std::vector<std::size_t>& markers() const { return markers_; }

private:
  std::vector<mesh::MeshBody*> meshes_;
  std::vector<std::size_t> markers_;
};

} // namespace pstac::coupling
