// The flow solver on all ranks against the same run on rank 0 alone: a driven cavity with a
// periodic channel beside it gives the same velocities within the pressure solve's tolerance.
#include "cfd/flow_output.hpp"
#include "cfd/petsc_session.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
using namespace pstac::cfd;

namespace {

std::vector<std::array<double, 4>> run_case(MPI_Comm comm, bool periodic_x) {
  std::array<AxisSpec, 3> axes;
  for (int a = 0; a < 3; ++a) {
    axes[a].cells = a == 2 ? 1 : 24;
    axes[a].grading = a == 1 ? Grading::Tanh : Grading::Uniform;
    axes[a].stretch = 1.3;
  }
  const FluidGrid grid(axes, 2, {periodic_x, false, false}, 2, "test");
  int n = 1;
  MPI_Comm_size(comm, &n);
  const PatchPlan plan = standalone_patches(grid, n, 4);
  const FluidLayout layout(grid, plan.cuts, plan.owner, comm);
  Boundaries bc;
  bc.side[1][1] = Side{SideKind::Wall, {1.0, 0, 0}, Profile::Uniform};
  if (periodic_x) {
    Side p;
    p.kind = SideKind::Periodic;
    bc.side[0] = {p, p};
  }
  FlowSettings fs;
  fs.momentum.nu = 0.01;
  fs.momentum.upwind = 0.1;
  fs.rtol = 1e-12;
  FlowSolver flow(layout, bc, fs);
  for (int s = 0; s < 200; ++s) flow.step(flow.stable_dt());
  std::vector<Vec3> pts;
  for (int i = 0; i < 40; ++i) pts.push_back({0.05 + 0.023 * i, 0.1 + 0.021 * i, 0.5});
  return sample_points(flow, pts);
}

} // namespace

TEST_CASE("the flow does not depend on the rank count") {
  ensure_petsc({});
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm alone;
  MPI_Comm_split(MPI_COMM_WORLD, rank == 0 ? 0 : MPI_UNDEFINED, 0, &alone);
  for (bool periodic : {false, true}) {
    const auto all = run_case(MPI_COMM_WORLD, periodic);
    std::vector<double> one(all.size() * 4, 0.0);
    if (rank == 0) {
      const auto s = run_case(alone, periodic);
      for (std::size_t i = 0; i < s.size(); ++i)
        for (int c = 0; c < 4; ++c) one[4 * i + c] = s[i][c];
    }
    MPI_Bcast(one.data(), static_cast<int>(one.size()), MPI_DOUBLE, 0, MPI_COMM_WORLD);
    double worst = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < all.size(); ++i)
      for (int c = 0; c < 2; ++c) {
        worst = std::max(worst, std::fabs(all[i][c] - one[4 * i + c]));
        scale = std::max(scale, std::fabs(one[4 * i + c]));
      }
    INFO("periodic " << periodic << ": largest difference " << worst << " of " << scale);
    REQUIRE(scale > 0.05);
    REQUIRE(worst < 1e-8 * scale);
  }
  if (alone != MPI_COMM_NULL) MPI_Comm_free(&alone);
}
