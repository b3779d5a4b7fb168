// Roma et al.'s kernel: for any offset its weights on the grid sum to 1, have no first moment
// and squares summing to 1/2 (the properties that make interpolation and spreading conserve
// force and torque), and vanish beyond 1.5 cells.
#include "cfd/delta_kernel.hpp"
#include "pstac_catch.hpp"

using namespace pstac::cfd;

TEST_CASE("the three-point kernel keeps its moment conditions at every offset") {
  for (double r = 0.0; r < 1.0; r += 0.0625) {
    double sum = 0.0, first = 0.0, square = 0.0;
    for (int j = -3; j <= 3; ++j) {
      const double w = roma_phi(r - j);
      sum += w;
      first += (r - j) * w;
      square += w * w;
    }
    INFO("offset " << r);
    REQUIRE(sum == Approx(1.0).epsilon(1e-12));
    REQUIRE(std::fabs(first) < 1e-12);
    REQUIRE(square == Approx(0.5).epsilon(1e-12));
  }
  REQUIRE(roma_phi(1.5) == Approx(0.0).margin(1e-15));
  REQUIRE(roma_phi(1.6) == 0.0);
  REQUIRE(roma_phi(-0.3) == roma_phi(0.3));
}
