// Sample files: a prepared (e.g. bonded) grain sample saved once and loaded by later tests,
// which may hold other bodies than the run that made it (a point-load test, a drilling rig).
#pragma once

#include "core/vec3.hpp"
#include "dem/solver.hpp"

#include <filesystem>

namespace pstac::io {

// Where the sample was made: the mould's core (cylinder base centre, unit axis, radius,
// height), so a test can place its tools against it.
struct SampleGeometry {
  Vec3 base;
  Vec3 axis{0.0, 0.0, 1.0};
  double radius = 0.0, height = 0.0;
};

// Collective. Writes the owned particles of every rank with their pair springs and, when the
// solver has a BondSet, their bonds (no wall or mesh springs: the next test has its own
// bodies); rank 0 writes `path` atomically with a checksum.
void write_sample(dem::Solver& solver, const std::filesystem::path& path,
                  const SampleGeometry& geometry);

// Collective. Loads the sample into a solver that has no particles yet: at its time, with its
// particles' material names looked up in this solver's table, bonds into its BondSet. A
// missing, damaged or foreign file, a material this configuration lacks, grains outside its
// domain or a bonded sample without a BondSet to take the bonds are InputErrors naming the file.
SampleGeometry read_sample(dem::Solver& solver, const std::filesystem::path& path);

} // namespace pstac::io
