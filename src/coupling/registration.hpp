// Adds the particle-fluid scenario ("coupled") to the scenario registry; the application calls it.
#pragma once

namespace pstac::coupling {

void register_coupled();

} // namespace pstac::coupling
