// The [SECTION] sample of a test that starts from a prepared sample file (point_load, drilling).
#pragma once

#include "core/config/config.hpp"
#include "dem/solver.hpp"
#include "io/sample_file.hpp"

#include <string>

namespace pstac::scenarios {

// Collective. Reads [section] sample into the solver, which was built with the one fill of the
// run that made it: the fill is marked done (the sample is it). Errors name [section] sample.
io::SampleGeometry load_sample(const config::Config& cfg, const std::string& section,
                               dem::Solver& solver);

} // namespace pstac::scenarios
