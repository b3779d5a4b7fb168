#include "io/measured_data.hpp"
#include "pstac_catch.hpp"
#include "studies/energy_match.hpp"

using namespace pstac;

TEST_CASE("simulated and measured flow energy are compared at the same blade height", "[studies]") {
  const io::MeasuredData meas = io::parse_measured_data("# pstac measured data v1\n"
                                                        "# experiment: ft4_downward\n"
                                                        "# source: test\n"
                                                        "# replicates: 1\n"
                                                        "height [mm], cumulative_energy [mJ]\n"
                                                        "14, 0\n10, 4\n6, 12\n2, 30\n",
                                                        "m.csv");
  scenarios::RheometerOutcome sim;
  sim.height = {0.014, 0.010, 0.008, 0.005};
  sim.energy = {0.0, 0.003, 0.006, 0.011};
  const studies::EnergyMatch m = studies::match_energy(sim, meas);
  CHECK(m.height == Approx(0.005)); // the simulation stopped higher
  CHECK(m.simulated == Approx(0.011));
  CHECK(m.measured == Approx(0.012 + 0.25 * 0.018)); // between 6 mm and 2 mm
  sim.height = {0.014, 0.001};
  sim.energy = {0.0, 0.05};
  const studies::EnergyMatch deep = studies::match_energy(sim, meas);
  CHECK(deep.height == Approx(0.002)); // the measurement stopped higher
  CHECK(deep.measured == Approx(0.030));
  CHECK(deep.simulated == Approx(0.05 * 12.0 / 13.0));
}

TEST_CASE("interpolation clamps at the ends and works both ways", "[studies]") {
  CHECK(studies::interpolate({0.0, 1.0}, {0.0, 10.0}, 0.25) == Approx(2.5));
  CHECK(studies::interpolate({1.0, 0.0}, {10.0, 0.0}, 0.25) == Approx(2.5));
  CHECK(studies::interpolate({0.0, 1.0}, {0.0, 10.0}, 2.0) == 10.0);
  CHECK(studies::interpolate({0.0, 1.0}, {0.0, 10.0}, -2.0) == 0.0);
}
