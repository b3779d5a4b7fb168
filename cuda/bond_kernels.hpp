// Launchers of the bond kernels (internal to cuda/): bonded-particle forces on the device with
// the PSTAC_HD laws of dem/contact/bond_law.hpp and parallel_bond_law.hpp.
#pragma once

#include "dem/contact/parallel_bond_law.hpp"
#include "kernels.hpp"

#include <cstdint>

namespace pstac::cuda {

// Status of a device bond.
enum : std::uint8_t { kBondIntact = 0, kBondTension = 1, kBondShear = 2, kBondLost = 3 };

// The bonds of a run, structure of arrays in (lo, hi) gid order, and each particle's incidence
// list: entries inc[inc_start[i] .. inc_end[i]) are 2 k + side for the bonds k of particle i
// (side 0: i is the bond's lower-gid end), ascending in k, so that a particle's bond forces
// are summed in (lo, hi) order, as the CPU adds them.
struct BondView {
  int n = 0;
  bool parallel = false;
  dem::ParallelBondParams pb;
  dem::BondState* state = nullptr;
  std::int32_t* end_lo = nullptr; // slots of the two ends
  std::int32_t* end_hi = nullptr;
  std::uint8_t* status = nullptr;
  long long* break_step = nullptr; // the step whose evaluation broke it
  Vec3* break_x = nullptr;         // the bond point then
  Vec3* force = nullptr;           // this step's force on the lower end (the upper gets -force)
  Vec3* torque_lo = nullptr;
  Vec3* torque_hi = nullptr;
  const std::int32_t* inc_start = nullptr;
  const std::int32_t* inc_end = nullptr;
  const std::int32_t* inc = nullptr;
};

// Each intact bond's force of step `step` (bond_force() or parallel_bond_force(), advancing its
// shear, twist and bend); a bond reaching its strength is marked broken with `step_no` and its
// point, and gives no force. Then every owned particle adds its bonds' forces and torques (the
// torques only with rotation on) to what the pair and mesh kernels wrote. Both skip a step at or
// after one that exceeded skin/2, as launch_forces does (the host evaluates it again).
void launch_bond_forces(const ParticleView& p, const BondView& b, const StepParams& sp,
                        DeviceFlags* flags, int step, long long step_no, cudaStream_t s);

// After a rebuild's permutation (new slot i was old slot order[i], i < valid of old_n): the
// ends follow their particles; a bond with an end lost (left the domain) is marked kBondLost.
// new_of_old must hold old_n entries (scratch).
void launch_bond_remap(const BondView& b, const std::int32_t* order, int valid, int old_n,
                       std::int32_t* new_of_old, cudaStream_t s);

// Keys (the end's slot, or `n` for a bond that is not intact) and values (2 k + side) of the
// incidence entries, 2 b.n of each, for the sort that builds the incidence lists.
void launch_bond_incidence_keys(const BondView& b, int n, std::int32_t* keys, std::int32_t* values,
                                cudaStream_t s);

} // namespace pstac::cuda
