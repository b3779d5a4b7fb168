// The projection's pressure Poisson equation on the MAC grid: matrix, right-hand side, correction.
#pragma once

#include "cfd/boundary.hpp"
#include "cfd/fluid_halo.hpp"

#include <cstdint>
#include <vector>

namespace pstac::cfd {

struct MatrixEntry {
  std::int64_t row, col;
  double value;
};

// The rows of this rank's owned cells of -sum_faces A/h (p_nb - p) (symmetric positive
// (semi-)definite): walls, inflows and symmetry planes are zero-gradient, an outflow side
// holds p = 0 on its face, periodic sides couple across. `number` holds every cell's global
// number (ghosts filled by the centre halo).
// With `weight` (one value per face, ghosts filled: a coupled run's fluid fraction), each
// face's coefficient is multiplied by it: -div(w grad p).
std::vector<MatrixEntry> pressure_matrix(const FluidLayout& layout, const Boundaries& bc,
                                         const std::vector<PatchArray>& number,
                                         const VelocityParts* weight = nullptr);

// Global numbers of the owned cells in every centre array, ghosts filled from their owners.
std::vector<PatchArray> cell_numbers(const FluidLayout& layout, const FluidHalo& centre_halo);

// -(1/dt) sum_a A_a (F_a(i+1) - F_a(i)) per owned cell, in numbering order (F's ghosts filled).
// With `weight`, the fluxes are w F (div(w F)); with `source`, (cell values, e.g. d eps/dt)
// its integral over the cell is added to the net outflow first.
std::vector<double> pressure_rhs(const FluidLayout& layout, const VelocityParts& f, double dt,
                                 const VelocityParts* weight = nullptr,
                                 const std::vector<PatchArray>* source = nullptr);

// u = F - dt grad p on the owned faces that are not fixed by a boundary condition (p's ghosts
// filled, boundary ghosts included). Returns this rank's largest |u(new) - u(old)| over those
// faces (the faces a boundary condition fixes do not change).
double correct_velocity(const FluidLayout& layout, const Boundaries& bc, const VelocityParts& f,
                        const std::vector<PatchArray>& p, double dt, VelocityParts& u);

// Largest |div u| * cell volume / cell face area (a velocity) over the owned cells, all ranks.
// With `weight`, of w u (a coupled run's superficial velocity).
double max_divergence(const FluidLayout& layout, const VelocityParts& u,
                      const VelocityParts* weight = nullptr);

} // namespace pstac::cfd
