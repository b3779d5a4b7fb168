// Adds the CFD scenario ("cfd") to the scenario registry; the application calls it.
#pragma once

namespace pstac::cfd {

void register_cfd();

} // namespace pstac::cfd
