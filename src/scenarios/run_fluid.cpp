#include "scenarios/run_fluid.hpp"

namespace pstac::scenarios {

namespace {
FluidPlugin& plugin() {
  static FluidPlugin p;
  return p;
}
} // namespace

void set_fluid_plugin(const FluidPlugin& p) {
  plugin() = p;
}

const FluidPlugin& fluid_plugin() {
  return plugin();
}

} // namespace pstac::scenarios
