// Adds the studies (calibrate, fill_height, synthesize, diagnose) to the scenario registry.
#pragma once

namespace pstac::studies {

// Idempotent; the application calls it before it looks up a scenario.
void register_studies();

} // namespace pstac::studies
