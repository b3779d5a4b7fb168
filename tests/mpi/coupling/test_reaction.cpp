// The particle-fluid exchange conserves momentum on 1, 2 and 4 ranks: the body force the
// fluid receives (per fluid mass, over each face's control volume, fluid fraction and the
// time it gathered over) sums to minus the particles' drag impulse, on a fully periodic grid
// (no wall faces to take a share). Particles at rest in a uniform stream, a few DEM steps.
#include "cfd/grid_loops.hpp"
#include "cfd/petsc_session.hpp"
#include "coupling/fluid_coupling.hpp"
#include "mpi/fluid_test_grid.hpp"
#include "pstac_catch.hpp"

#include <cmath>
#include <random>

using namespace pstac;
using namespace pstac::cfd;
using namespace pstac::coupling;

TEST_CASE("the drag's reaction on the fluid is minus the particles' drag impulse") {
  ensure_petsc({});
  int nranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nranks);
  std::array<AxisSpec, 3> axes;
  for (int a = 0; a < 3; ++a) {
    axes[a].lo = 0.0;
    axes[a].hi = 8e-3;
    axes[a].cells = 8;
  }
  const FluidGrid g(axes, 3, {true, true, true}, 2, "test");
  const PatchPlan plan = standalone_patches(g, nranks, 2);
  const FluidLayout layout(g, plan.cuts, plan.owner, MPI_COMM_WORLD);
  Boundaries bc;
  Side periodic;
  periodic.kind = SideKind::Periodic;
  for (int a = 0; a < 3; ++a) bc.side[a] = {periodic, periodic};
  FlowSettings fs;
  fs.momentum.nu = 1e-5;
  fs.initial_velocity = {2e-3, -1e-3, 5e-4};
  FlowSolver flow(layout, bc, fs);
  for (const DragLaw law : {DragLaw::SchillerNaumann, DragLaw::DiFelice, DragLaw::Gidaspow}) {
    CouplingSettings cs;
    cs.drag = law;
    cs.density = 1000.0;
    cs.viscosity = 1e-2;
    FluidCoupling coupling(flow, cs);
    // The same 300 particles on every rank; each rank keeps those in its own cells.
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 8e-3);
    dem::ParticleStore p;
    std::vector<std::int32_t> owned;
    for (int i = 0; i < 300; ++i) {
      const Vec3 x{u(rng), u(rng), u(rng)};
      std::array<int, 3> c{};
      for (int a = 0; a < 3; ++a) c[a] = g.cell_near(a, comp(x, a));
      for (std::size_t k = 0; k < layout.local().size(); ++k) {
        const Patch& pa = layout.local_patch(static_cast<int>(k));
        bool in = true;
        for (int a = 0; a < 3; ++a) in = in && c[a] >= pa.lo[a] && c[a] < pa.lo[a] + pa.n[a];
        if (in) owned.push_back(static_cast<std::int32_t>(p.add(i, x, 2e-4, 2500.0, 0, 0)));
      }
    }
    coupling.update_fields(p, owned); // the solid fraction first, as a run does
    const double dt = 1e-4;
    Vec3 impulse;
    for (int s = 0; s < 3; ++s) {
      for (const std::int32_t i : owned) p.f[i] = {};
      coupling.add_forces(p, owned, dt);
      coupling.reduce(MPI_COMM_WORLD);
      impulse += coupling.drag_force() * dt;
    }
    coupling.update_fields(p, owned);
    Vec3 received;
    const VelocityParts& body = flow.body_force();
    for (int c = 0; c < 3; ++c)
      for (std::size_t kk = 0; kk < layout.local().size(); ++kk)
        for_interior_faces(layout, static_cast<int>(kk), c, [&](const std::array<int, 3>& f) {
          double cv = 1.0;
          for (int a = 0; a < 3; ++a) cv *= a == c ? g.centre_gap(a, f[a]) : g.width(a, f[a]);
          comp_ref(received, c) += body[c][kk].at(f) * cv *
                                   flow.face_fluid_fraction()[c][kk].at(f) * cs.density * 3 * dt;
        });
    double r[3] = {received.x, received.y, received.z};
    MPI_Allreduce(MPI_IN_PLACE, r, 3, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    INFO("law " << static_cast<int>(law) << ", drag impulse " << impulse.x << " " << impulse.y
                << " " << impulse.z);
    REQUIRE(norm(impulse) > 0.0);
    REQUIRE(r[0] == Approx(-impulse.x).epsilon(1e-10));
    REQUIRE(r[1] == Approx(-impulse.y).epsilon(1e-10));
    REQUIRE(r[2] == Approx(-impulse.z).epsilon(1e-10));
  }
}
