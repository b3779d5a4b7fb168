// Checkpoint and restart of a DEM run (particles with all contact history, solver clock,
// insertion progress, walls, mesh springs) in one HDF5 file; restart on any rank count.
#pragma once

#include "dem/solver.hpp"

#include <filesystem>

namespace pstac::io {

// Collective. Gathers every rank's particles onto rank 0, which writes `path` atomically
// (a temporary file renamed into place), so an interrupted write leaves the previous one.
void write_checkpoint(dem::Solver& solver, const std::filesystem::path& path);

// Collective. Every rank reads `path`; the particles are shared out and the first rebuild
// moves them to their blocks' owners, so the rank count may differ from the writer's.
// The solver must be built from the same configuration (materials, walls, inserters,
// meshes); a mismatch in their counts is an InputError naming the file.
void read_checkpoint(dem::Solver& solver, const std::filesystem::path& path);

} // namespace pstac::io
