// Particle-steps a run still has ahead of it, counting particles that pours will add: the
// progress ETA scales with them, not with simulated time alone.
#pragma once

#include "dem/solver.hpp"

namespace pstac::scenarios {

// Particle-steps from time `now` to `end` at step `dt`, with `count` particles now and the
// particles every unfinished inserter will add before `end` (pours at their rate, lattice and
// random fills at their start time). Lost particles are not foreseen.
double particle_steps_ahead(const std::vector<dem::Inserter>& inserters, double count, double now,
                            double end, double dt);

} // namespace pstac::scenarios
