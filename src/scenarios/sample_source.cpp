#include "scenarios/sample_source.hpp"

#include "core/error.hpp"

namespace pstac::scenarios {

io::SampleGeometry load_sample(const config::Config& cfg, const std::string& section,
                               dem::Solver& solver) {
  io::SampleGeometry g;
  try {
    g = io::read_sample(solver, cfg.string(section, "sample"));
  } catch (const CollectiveInputError& e) { // the same on every rank
    throw CollectiveInputError(cfg.where(section, "sample") + ": " + e.what());
  }
  dem::Inserter& fill = solver.inserters().front();
  dem::Inserter::State st = fill.state();
  st.done = true;
  fill.set_state(st);
  return g;
}

} // namespace pstac::scenarios
