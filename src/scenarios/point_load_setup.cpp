#include "scenarios/point_load_setup.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "dem/local_damping.hpp"
#include "io/collective_error.hpp"
#include "mesh/generators.hpp"
#include "mesh/generators_solids.hpp"
#include "mesh/mesh_setup.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace pstac::scenarios {

namespace {

constexpr const char* kS = "point_load";

using config::Dim;
using config::Type;

using config::real_key;

} // namespace

void add_point_load_schema(config::Schema& schema) {
  make_duration_optional(schema, "point_load: 0 (default) runs until the sample fails or the "
                                 "platen has travelled max_displacement; a value > 0 caps it.");
  auto& s = schema.section(kS);
  s.required = true;
  s.help = "The ASTM D5731 point-load test of a bonded core (thesis §10.2): the [insert.NAME] "
           "random fill of a cylinder is compacted by a piston to core_height, held, bonded, "
           "released from the mould, and pressed between two platens until the load drops; "
           "P, D, I_s = P/D^2 and sigma_c = k I_s. See docs/point_load.md.";
  s.keys = {
      config::key("sample", Type::String, Dim::None, "",
                  "A sample.h5 written by an earlier point_load run of the same mould and fill "
                  "(relative to the working directory): test it instead of making one."),
      real_key("core_height", Dim::Length, "23mm",
               "Height the piston compacts the fill to (thesis: 23 mm, for a 36 mm core).", 1e-6,
               10),
      config::choice("loading", {"axial", "diametral"}, "axial",
                     "axial: platens on the core's flat faces, along its axis; diametral: across "
                     "its side (along x, at mid-height), the core held by frictionless guides "
                     "(guide_gap) that catch it if it slips out between the tips."),
      real_key("guide_gap", Dim::Length, "0",
               "diametral: gap between the core and its guides, two plates beside it (y) and "
               "two beyond its faces (z, from the mould's release on); 0: two of the largest "
               "grain diameters (nearer guides squeeze the core sideways as it flattens).",
               0.0, 1.0),
      config::key("mould_material", Type::String, Dim::None, "mould",
                  "Material of the mould's tube, floor and piston."),
      config::key("platen_material", Type::String, Dim::None, "vessel",
                  "Material of the two platens."),
      real_key("compaction_speed", Dim::Velocity, "50mm/s",
               "Speed of the piston pressing the fill.", 1e-9, 1e3),
      real_key("confining_pressure", Dim::Pressure, "0",
               "> 0: the piston presses the fill with this stress (its force over the core's "
               "section, held by a servo on its speed, at most compaction_speed) from the start "
               "of compaction until bonding, the rigid tube holding the sides; the core's height "
               "is then what the pressure gives (reported as point_load.pressed_height_m; "
               "core_height only sets how long the compaction lasts). 0: the piston is driven "
               "to core_height.",
               0.0, 1e10),
      real_key("hold_time", Dim::Time, "10ms",
               "Piston held at core_height; at its end the grains are bonded.", 0.0, 1e3),
      real_key("release_time", Dim::Time, "10ms",
               "Then piston and floor back off by release_gap over this time; at its end the mould "
               "(tube, floor, piston) is retired: it touches nothing.",
               1e-9, 1e3),
      real_key("release_gap", Dim::Length, "0", "How far they back off (0: the largest diameter).",
               0.0, 1.0),
      real_key("prep_damping", Dim::None, "0.7",
               "Local damping (each force component reduced by this fraction of its size against "
               "the motion, as PFC's default) until the test begins: the sample comes to rest "
               "instead of ringing; the test itself is undamped.",
               0.0, 0.99),
      real_key("relax_time", Dim::Time, "10ms", "The free, bonded core settles before the test.",
               0.0, 1e3),
      real_key("tip_radius", Dim::Length, "5mm", "Platen tip radius (ASTM D5731: 5 mm).", 1e-6,
               1.0),
      real_key("cone_angle", Dim::Angle, "60deg", "Platen cone's included angle (ASTM D5731: 60°).",
               0.01, 3.1),
      real_key("platen_height", Dim::Length, "20mm", "Length of each platen from its tip.", 1e-6,
               1),
      real_key("clearance", Dim::Length, "0",
               "Gap between each platen and the sample when the approach ends (0: 5 % of the "
               "largest diameter).",
               0.0, 1.0),
      real_key("approach_speed", Dim::Velocity, "0.5m/s",
               "Speed of the platens closing in (they stop clearance short of the sample).", 1e-9,
               1e3),
      real_key("loading_rate", Dim::Velocity, "0.2mm/s",
               "Displacement rate of the moving platen (thesis: 0.2 mm/s). Faster loading is "
               "quasi-static only while the peak load does not depend on it (docs/point_load.md).",
               1e-12, 1e3),
      real_key("max_displacement", Dim::Length, "0",
               "The test ends without failure after this travel (0: 30 % of the core's "
               "height).",
               0.0, 1.0),
      real_key("load_drop", Dim::None, "0.5",
               "Failure: the load falls below (1 - load_drop) times its peak so far (or is still "
               "below it when the travel ends).",
               0.01, 0.99),
      real_key("confirm_displacement", Dim::Length, "0",
               "... and stays below it while the platen travels this far (0: a quarter of the "
               "largest diameter), so that a grain chipped off under a tip is not failure.",
               0.0, 1.0),
      real_key("k_factor", Dim::None, "25",
               "k of sigma_c = k I_s (eq. 10.9; 17.5-24.5 by size and shape; the thesis takes 25 "
               "for Castlegate).",
               0.01, 1e3),
  };
}

namespace {

struct Fill {
  dem::Region region;
  double d_max = 0.0;
};

// The one [insert.NAME]: a random fill of a cylinder region, which sets the mould.
Fill check_fill(const config::Config& cfg, const dem::Solver& solver) {
  const auto& ins = solver.inserters();
  const auto names = cfg.instances("insert");
  if (ins.size() != 1)
    throw InputError(fmt::format("{}: point_load takes one [insert.NAME] section (the fill of "
                                 "the mould), not {}",
                                 cfg.source_file(), ins.size()));
  const std::string sec = "insert." + names.front();
  const dem::InsertSpec& spec = ins.front().spec();
  if (spec.mode == dem::InsertSpec::Mode::Pour)
    throw InputError(cfg.where(sec, "mode") + ": point_load fills its mould at once: mode = "
                                              "random or lattice");
  if (spec.region.kind != dem::Region::Kind::Cylinder)
    throw InputError(cfg.where(sec, "region") + ": point_load's fill is the mould: region = "
                                                "cylinder (its radius and base are the core's)");
  return {spec.region, spec.sizes.max_diameter()};
}

// Tube, floor and piston: the piston presses the fill to core_height, holds, and with the
// floor backs off after bonding; all three touch nothing from the end of the release on.
void add_mould(const config::Config& cfg, const Fill& fill, PointLoadSetup& out) {
  dem::Solver& solver = *out.dem.solver;
  const int mat =
      solver.materials().index(cfg.string(kS, "mould_material"), cfg.where(kS, "mould_material"));
  const double d = fill.d_max, R = fill.region.radius;
  const Vec3 base = fill.region.base;
  const double top = base.z + fill.region.height + 0.25 * d; // the piston starts above the fill
  const double H = out.core.height;
  mesh::CylinderSpec tube;
  tube.base = base - Vec3{0.0, 0.0, d};
  tube.radius = R;
  tube.height = top - tube.base.z + d;
  tube.n_theta = std::max(48, static_cast<int>(std::ceil(4.0 * M_PI * R / d)));
  mesh::PlateSpec floor;
  floor.origin = base - Vec3{R + d, R + d, 0.0};
  floor.u = {2 * (R + d), 0.0, 0.0};
  floor.v = {0.0, 2 * (R + d), 0.0};
  mesh::PlateSpec piston = floor; // normal -z: towards the fill
  piston.origin.z = top;
  std::swap(piston.u, piston.v);

  const double speed = cfg.real(kS, "compaction_speed");
  const double gap = cfg.real_or(kS, "release_gap", d);
  const double t0 = solver.inserters().front().spec().start;
  auto& T = out.times;
  T.compaction_end = t0 + (top - (base.z + H)) / speed;
  // Bonded under the compaction's stress at the end of the hold (the bonds then carry what the
  // contacts give back on release, like PFC's locked-in stress); released after.
  T.bond = T.compaction_end + cfg.real(kS, "hold_time");
  T.release_end = T.bond + cfg.real(kS, "release_time");
  T.load_start = T.release_end + cfg.real(kS, "relax_time");
  const double back_off = gap / (T.release_end - T.bond);
  std::unique_ptr<mesh::Motion> press;
  if (const double p = cfg.real(kS, "confining_pressure"); p > 0.0) {
    // Under stress control the servo runs through compaction and hold, up to the bonding.
    mesh::ServoMotionSpec servo;
    servo.travel = {0.0, 0.0, -1.0};
    servo.origin = piston.origin;
    servo.target_force = p * M_PI * R * R;
    servo.max_speed = speed;
    servo.start = t0;
    servo.end = T.bond;
    auto m = std::make_unique<mesh::ServoMotion>(servo);
    m->append({T.bond, T.release_end, -back_off, 0.0});
    out.servo = m.get();
    press = std::move(m);
  } else {
    auto m = std::make_unique<mesh::ProgramMotion>(Vec3{0.0, 0.0, -1.0}, piston.origin);
    m->append({t0, T.compaction_end, speed, 0.0});
    m->append({T.bond, T.release_end, -back_off, 0.0});
    press = std::move(m);
  }
  auto lower = std::make_unique<mesh::ProgramMotion>(Vec3{0.0, 0.0, -1.0}, floor.origin);
  lower->append({T.bond, T.release_end, back_off, 0.0});
  out.tube = mesh::add_mesh_body(solver, "mould_tube", mesh::make_cylinder_inside(tube), mat,
                                 std::make_unique<mesh::ConstantMotion>(mesh::fixed_motion()));
  out.floor =
      mesh::add_mesh_body(solver, "mould_floor", mesh::make_plate(floor), mat, std::move(lower));
  out.piston =
      mesh::add_mesh_body(solver, "piston", mesh::make_plate(piston), mat, std::move(press));
  for (mesh::MeshBody* b : {out.tube, out.floor, out.piston}) b->retire_at(T.release_end);
}

// Diametral loading's holding: a core squeezed across its side between two tips is unstable
// sideways (moving off the loading line shortens the chord between the tips) and along its
// axis; a free core slips out. Two plates beside it (normal y, guide_gap from its side) and two
// beyond its faces (normal z, guide_gap beyond where the floor and piston backed off, touching
// from the release's end on), of the mould's frictionless material, catch it if it starts to;
// they carry no load along the loading line (frictionless, normal across it).
void add_guides(const config::Config& cfg, const Fill& fill, PointLoadSetup& out) {
  dem::Solver& solver = *out.dem.solver;
  const int mat =
      solver.materials().index(cfg.string(kS, "mould_material"), cfg.where(kS, "mould_material"));
  const double d = fill.d_max, R = out.core.radius, H = out.core.height;
  const double g = cfg.real(kS, "guide_gap") > 0.0 ? cfg.real(kS, "guide_gap") : 2.0 * d;
  const double gap = cfg.real_or(kS, "release_gap", d);
  const Vec3 b = out.core.base;
  const double span = 2.0 * (R + 3.0 * d); // wide enough for the core and the tips' region
  auto plate = [&](const std::string& name, const Vec3& origin, const Vec3& u, const Vec3& v,
                   double from) {
    mesh::PlateSpec p;
    p.origin = origin;
    p.u = u;
    p.v = v;
    mesh::MeshBody* body =
        mesh::add_mesh_body(solver, name, mesh::make_plate(p), mat,
                            std::make_unique<mesh::ConstantMotion>(mesh::fixed_motion()));
    body->activate_at(from);
  };
  const double lo = b.z - gap - g, hi = b.z + H + gap + g; // the z guides
  const Vec3 c{b.x - 0.5 * span, b.y - 0.5 * span, 0.0};
  // Normals (u x v) towards the core.
  plate("guide_y_lo", {c.x, b.y - R - g, lo - d}, {0, 0, hi - lo + 2 * d}, {span, 0, 0}, -1e300);
  plate("guide_y_hi", {c.x, b.y + R + g, lo - d}, {span, 0, 0}, {0, 0, hi - lo + 2 * d}, -1e300);
  const double from = out.sample.empty() ? out.times.release_end : 0.0;
  plate("guide_z_lo", {c.x, c.y, lo}, {span, 0, 0}, {0, span, 0}, from);
  plate("guide_z_hi", {c.x, c.y, hi}, {0, span, 0}, {span, 0, 0}, from);
}

// The platens' tips at the start: on the loading line through the core's centre, outside the
// mould: above the piston's start and below the floor (axial), beyond the tube (diametral).
void add_platens(const config::Config& cfg, const Fill& fill, PointLoadSetup& out) {
  dem::Solver& solver = *out.dem.solver;
  const int mat =
      solver.materials().index(cfg.string(kS, "platen_material"), cfg.where(kS, "platen_material"));
  const double d = fill.d_max;
  out.loading = cfg.string(kS, "loading");
  out.centre = out.core.base + Vec3{0.0, 0.0, 0.5 * out.core.height};
  const double gap = cfg.real_or(kS, "release_gap", d);
  if (out.loading == "diametral") {
    // Across the side at mid-height: the platen at +x moves towards the one at -x; both
    // start outside the mould's tube.
    out.axis = {-1.0, 0.0, 0.0};
    out.moving_tip = out.fixed_tip = out.core.radius + 1.25 * d;
    add_guides(cfg, fill, out);
  } else {
    // Axial: the upper platen moves down onto the lower one.
    out.axis = {0.0, 0.0, -1.0};
    out.moving_tip = fill.region.base.z + fill.region.height + 1.25 * d - out.centre.z;
    // Below the floor's lowest point after it backs off.
    out.fixed_tip = 0.5 * out.core.height + gap + d;
  }
  mesh::PlatenConeSpec cone;
  cone.included_angle = cfg.real(kS, "cone_angle");
  cone.tip_radius = cfg.real(kS, "tip_radius");
  cone.height = cfg.real(kS, "platen_height");
  mesh::PlatenConeSpec moving = cone, fixed = cone;
  moving.tip = out.centre - out.axis * out.moving_tip;
  moving.tip_direction = out.axis;
  fixed.tip = out.centre + out.axis * out.fixed_tip;
  fixed.tip_direction = out.axis * -1.0;
  mesh::TriMesh mm, fm;
  try {
    mm = mesh::make_platen_cone(moving);
    fm = mesh::make_platen_cone(fixed);
  } catch (const InputError& e) {
    throw InputError(cfg.where(kS, "platen_height") + ": " + e.what());
  }
  auto mm_motion = std::make_unique<mesh::ProgramMotion>(out.axis, moving.tip, out.axis);
  auto fm_motion = std::make_unique<mesh::ProgramMotion>(out.axis, fixed.tip, out.axis * -1.0);
  out.moving_motion = mm_motion.get();
  out.fixed_motion = fm_motion.get();
  out.moving =
      mesh::add_mesh_body(solver, "platen_moving", std::move(mm), mat, std::move(mm_motion));
  out.fixed = mesh::add_mesh_body(solver, "platen_fixed", std::move(fm), mat, std::move(fm_motion));
  out.clearance = cfg.real_or(kS, "clearance", 0.05 * d);
  out.approach_speed = cfg.real(kS, "approach_speed");
  out.loading_rate = cfg.real(kS, "loading_rate");
  out.max_displacement =
      cfg.real_or(kS, "max_displacement",
                  0.3 * (out.loading == "diametral" ? 2.0 * out.core.radius : out.core.height));
  out.load_drop = cfg.real(kS, "load_drop");
  out.confirm_displacement = cfg.real_or(kS, "confirm_displacement", 0.25 * d);
  out.k_factor = cfg.real(kS, "k_factor");
}

void check_set_up(const config::Config& cfg, const Fill& fill, const PointLoadSetup& out) {
  const dem::Solver& solver = *out.dem.solver;
  if (!out.dem.bonds.set)
    throw InputError(cfg.where("bonds", "enabled") + ": point_load tests a bonded sample: "
                                                     "enable [bonds]");
  if (cfg.user_set("bonds", "time"))
    throw InputError(cfg.where("bonds", "time") + ": point_load bonds at the end of hold_time; "
                                                  "leave [bonds] time out");
  if (norm(solver.settings().gravity) != 0.0)
    throw InputError(cfg.where("simulation", "gravity") +
                     ": point_load holds the sample between the platens only; gravity would "
                     "drop it off them: set gravity = 0, 0, 0");
  const double H = out.core.height, d = fill.d_max;
  if (H > fill.region.height - d)
    throw InputError(fmt::format("{}: {:.4g} mm is not below the fill's height ({:.4g} mm, less "
                                 "a diameter): the piston would not compact it",
                                 cfg.where(kS, "core_height"), H * 1e3, fill.region.height * 1e3));
  if (H < 2 * d)
    throw InputError(fmt::format("{}: {:.4g} mm is less than two grain diameters",
                                 cfg.where(kS, "core_height"), H * 1e3));
  // The domain holds the mould and the platens' tips with a diameter to spare.
  const dem::Domain& dom = solver.domain();
  const double R = fill.region.radius;
  const Vec3 b = fill.region.base;
  const double gap = cfg.real_or(kS, "release_gap", d);
  const Vec3 need_lo = b - Vec3{R + 2 * d, R + 2 * d, gap + 1.5 * d};
  const Vec3 need_hi = b + Vec3{R + 2 * d, R + 2 * d, fill.region.height + 2.5 * d};
  if (!(dom.inside(need_lo) && dom.inside(need_hi)))
    throw InputError(fmt::format("{}: the domain must hold the mould and the platens' tips: "
                                 "at least ({:.4g}, {:.4g}, {:.4g}) to ({:.4g}, {:.4g}, {:.4g}) mm",
                                 cfg.where("domain", "lo"), need_lo.x * 1e3, need_lo.y * 1e3,
                                 need_lo.z * 1e3, need_hi.x * 1e3, need_hi.y * 1e3,
                                 need_hi.z * 1e3));
}

void build_here(const config::Config& cfg, PointLoadSetup& out) {
  const Fill fill = check_fill(cfg, *out.dem.solver);
  out.core.base = fill.region.base;
  out.core.radius = fill.region.radius;
  out.core.height = cfg.real(kS, "core_height");
  out.sample = cfg.string(kS, "sample");
  check_set_up(cfg, fill, out);
  // From a sample file the test starts at t = 0 with the sample free: no mould, no bonding.
  if (out.sample.empty()) {
    add_mould(cfg, fill, out);
    out.dem.bonds.time = out.times.bond;
  } else {
    out.dem.bonds.pending = false;
  }
  add_platens(cfg, fill, out);
  // Last, so that it damps each grain's whole force.
  out.dem.solver->add_contributor(
      std::make_unique<dem::LocalDamping>(cfg.real(kS, "prep_damping"), out.times.load_start));
  const double given = cfg.real("simulation", "duration");
  // The longest test: approach from the start positions, then max_displacement.
  const double longest = out.times.load_start +
                         (std::max(out.moving_tip, out.fixed_tip)) / out.approach_speed +
                         out.max_displacement / out.loading_rate;
  out.dem.duration = given > 0.0 ? given : longest;
}

} // namespace

PointLoadSetup build_point_load(const config::Config& cfg, MPI_Comm comm) {
  PointLoadSetup out;
  out.dem =
      build_dem(cfg, comm, {cfg.string(kS, "mould_material"), cfg.string(kS, "platen_material")});
  io::agree_on_input(comm, [&] { build_here(cfg, out); });
  return out;
}

double plan_loading(PointLoadSetup& s, const dem::Solver& solver) {
  // The free sample's extent along the loading axis, measured from the centre, over its
  // bonded grains: a loose grain floating off (no gravity) is not the core's face.
  double ext[2] = {-std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()};
  const std::unordered_set<std::int64_t> bonded = s.dem.bonds.set->bonded_grains();
  for (const std::int32_t i : solver.owned_indices()) {
    if (!bonded.count(solver.particles.gid[i])) continue;
    const double u = dot(solver.particles.x[i] - s.centre, s.axis);
    const double r = solver.particles.radius[i];
    ext[0] = std::max(ext[0], r - u); // towards the moving platen (-axis)
    ext[1] = std::max(ext[1], u + r); // towards the fixed one
  }
  MPI_Allreduce(MPI_IN_PLACE, ext, 2, MPI_DOUBLE, MPI_MAX, solver.comm());
  const double to_moving = s.moving_tip - ext[0] - s.clearance;
  const double to_fixed = s.fixed_tip - ext[1] - s.clearance;
  if (!(to_moving > 0.0 && to_fixed > 0.0))
    throw RunError(fmt::format("point_load: the sample reaches past the platens' start "
                               "({:.4g} and {:.4g} mm from its centre; the platens at {:.4g} and "
                               "{:.4g} mm): it has grown after release",
                               ext[0] * 1e3, ext[1] * 1e3, s.moving_tip * 1e3, s.fixed_tip * 1e3));
  const double t0 = solver.time;
  const double t_approach = std::max(to_moving, to_fixed) / s.approach_speed;
  s.moving_motion->append({t0, t0 + t_approach, to_moving / t_approach, 0.0});
  s.fixed_motion->append({t0, t0 + t_approach, to_fixed / t_approach, 0.0});
  const double t1 = t0 + t_approach;
  s.moving_motion->append({t1, t1 + s.max_displacement / s.loading_rate, s.loading_rate, 0.0});
  return t1;
}

} // namespace pstac::scenarios
