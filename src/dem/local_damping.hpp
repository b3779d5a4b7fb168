// Local (non-viscous) damping of the kind PFC applies by default: each component of a grain's
// force and torque is reduced by alpha times its size against the grain's motion. For bringing
// a sample to rest quickly (preparation), not for dynamics: it is off unless a scenario adds it.
#pragma once

#include "dem/force_contributor.hpp"

#include <limits>

namespace pstac::dem {

class LocalDamping : public ForceContributor {
public:
  // Active while the time is below `until`. Must be the last contributor, so that the force it
  // damps is the grains' whole force (pairs, walls, meshes, bonds).
  LocalDamping(double alpha, double until = std::numeric_limits<double>::infinity())
      : alpha_(alpha), until_(until) {}

  std::string name() const override { return "local_damping"; }
  void advance(double t, double) override { now_ = t; }
  void on_rebuild(const ParticleStore&) override {}
  void add_forces(ParticleStore& p, const std::vector<std::int32_t>& owned, double dt) override;
  void reduce(MPI_Comm) override {}
  void restart_at(double t, double) override { now_ = t; }

private:
  double alpha_, until_;
  double now_ = 0.0;
};

} // namespace pstac::dem
