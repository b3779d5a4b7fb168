#include "core/error.hpp"
#include "mesh/generators_solids.hpp"
#include "mesh/generators_spreader.hpp"
#include "mesh/motion_program.hpp"
#include "pstac_catch.hpp"

#include <cmath>

using namespace pstac;
using mesh::BladeEdge;
using mesh::BladeSpec;
using mesh::TriMesh;

TEST_CASE("blade: closed, outward, with the volume of its cross-section", "[mesh][generators]") {
  BladeSpec s;
  s.bottom_center = {0.01, 0.002, 5e-4};
  s.thickness = 1e-3;
  s.height = 8e-3;
  s.length = 4e-3;
  const double t = s.thickness, h = s.height, L = s.length;

  const TriMesh flat = mesh::make_blade(s);
  CHECK(flat.topology_warnings().empty());
  CHECK(mesh::enclosed_volume(flat) == Approx(t * h * L).epsilon(1e-12));
  CHECK(flat.lo().z == Approx(5e-4));
  CHECK(flat.lo().x == Approx(0.01 - 0.5 * t));
  CHECK(flat.hi().y - flat.lo().y == Approx(L));

  s.edge = BladeEdge::Round;
  s.n_round = 64;
  const TriMesh round = mesh::make_blade(s);
  CHECK(round.topology_warnings().empty());
  // Rectangle above the tip's centre plus the half disc (its polygon loses ~ π²/(6 n²)).
  const double half_disc = M_PI * t * t / 8;
  CHECK(mesh::enclosed_volume(round) == Approx((t * (h - 0.5 * t) + half_disc) * L).epsilon(1e-4));
  CHECK(round.lo().z == Approx(5e-4).margin(1e-12));

  s.edge = BladeEdge::Chamfer;
  s.chamfer_angle = M_PI / 6;
  const TriMesh ch = mesh::make_blade(s);
  CHECK(ch.topology_warnings().empty());
  CHECK(mesh::enclosed_volume(ch) ==
        Approx((t * h - 0.5 * t * t * std::tan(M_PI / 6)) * L).epsilon(1e-12));

  s.chamfer_angle = 1.55; // tan: 48, the cut rises 48 mm on an 8 mm blade
  CHECK_THROWS_AS(mesh::make_blade(s), InputError);
}

TEST_CASE("program motion: travel along one direction while spinning about another",
          "[mesh][motion]") {
  // A spreading roller: axis -y (the thesis' ω > 0 turns anticlockwise seen with x to the
  // right and z up), travel +x at 0.1 m/s from t = 0.2 to 0.4 s, ω = 5 rad/s.
  const Vec3 c{0.0, 0.0, 5.5e-3};
  mesh::ProgramMotion m({0.0, -1.0, 0.0}, c, {1.0, 0.0, 0.0});
  m.append({0.2, 0.4, 0.1, 5.0});
  m.advance(0.1, 1e-4, {});
  CHECK(m.pose().position.x == 0.0);
  CHECK(norm(m.velocity().linear) == 0.0);
  m.advance(0.3, 1e-4, {});
  CHECK(m.pose().position.x == Approx(0.01));
  CHECK(m.pose().position.z == Approx(5.5e-3));
  CHECK(m.velocity().linear.x == Approx(0.1));
  // The roller's lowest point moves at U + ω R along +x: anticlockwise pushes its underside
  // forward (counter-rotating).
  const Vec3 arm{0.0, 0.0, -5e-3}; // from the axis to the point now lowest
  const Vec3 v = m.velocity().linear + cross(m.velocity().omega, arm);
  CHECK(v.x == Approx(0.1 + 5.0 * 5e-3));
  m.advance(1.0, 1e-4, {});
  CHECK(m.pose().position.x == Approx(0.02));
  CHECK(norm(m.velocity().omega) == 0.0);
}
