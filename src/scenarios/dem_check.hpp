// pstac --check for the particle scenarios: builds what a run builds (materials and the law of
// every pair that can meet, walls, meshes with their STL files, size tables, the particles of
// t = 0, the restart file) short of stepping, prints the derived time step, and writes nothing.
#pragma once

#include "core/config/config.hpp"
#include "scenarios/registry.hpp"

#include <string>
#include <vector>

namespace pstac::scenarios {

// `body_materials`: materials of bodies the scenario builds itself (see build_dem).
int check_dem(const config::Config& cfg, const RunContext& ctx,
              const std::vector<std::string>& body_materials = {});

} // namespace pstac::scenarios
