// Direct-forcing immersed boundaries (Uhlmann 2005): markers drive the tentative velocity to
// the bodies' velocity through the regularised delta function.
#pragma once

#include "cfd/fluid_halo.hpp"
#include "cfd/immersed_body.hpp"
#include "cfd/momentum.hpp"

#include <array>
#include <memory>
#include <vector>

namespace pstac::cfd {

// The load the fluid puts on a body, per unit fluid density (times rho: newtons, N m).
struct BodyLoad {
  Vec3 force, torque;
};

using FaceHalos = std::array<std::unique_ptr<FluidHalo>, 3>;

// Per step, after the momentum step: U_l = sum delta F (interpolated at marker l by the rank
// owning its cell, then shared), force f_l = (V_l - U_l) / dt, spread back as
// F += dt sum_l f_l delta dV_l onto each rank's own faces (every rank spreads every marker,
// so no sums cross ranks and the result does not depend on the rank count), F's halo again;
// `iterations` > 1 repeats it (multi-direct forcing, Luo et al. 2007) for a tighter no-slip.
// The kernel takes the cell widths at the marker: the grid should be uniform within two
// cells of the body (check_uniform_near says where it is not).
class DirectForcing {
public:
  DirectForcing(const FluidLayout& layout, int iterations);

  // Loads on each body from this step's forcing (reaction of the force on the fluid;
  // the momentum of the fluid inside a moving body is not included). Collective.
  std::vector<BodyLoad> apply(const std::vector<ImmersedBody>& bodies, const FaceHalos& halos,
                              double dt, VelocityParts& f) const;

  // The largest relative change of cell width within the kernel's reach of any marker.
  double width_variation_near(const std::vector<ImmersedBody>& bodies) const;

private:
  const FluidLayout& layout_;
  int iterations_;
  std::vector<int> local_of_;
};

} // namespace pstac::cfd
