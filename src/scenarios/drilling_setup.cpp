#include "scenarios/drilling_setup.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "io/collective_error.hpp"
#include "io/sample_file.hpp"
#include "mesh/generators.hpp"
#include "mesh/generators_bit.hpp"
#include "mesh/mesh_setup.hpp"
#include "mesh/stl_io.hpp"
#include "scenarios/sample_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <limits>
#include <unordered_set>

namespace pstac::scenarios {

namespace {

constexpr const char* kS = "drilling";

using config::Dim;
using config::Type;

using config::real_key;

} // namespace

void add_drilling_schema(config::Schema& schema) {
  make_duration_optional(schema, "drilling: 0 (default) runs until the bit reaches target_depth "
                                 "or max_time; a value > 0 caps it.");
  auto& s = schema.section(kS);
  s.required = true;
  s.help = "A drag bit pressed by a constant weight on bit (WoB) and turning at rpm drills a "
           "bonded core (a point_load sample.h5) held in a sleeve (thesis ch. 11): depth "
           "against time, rate of penetration, torque, mechanical specific energy, cuttings. "
           "See docs/drilling.md.";
  s.keys = {
      config::required(config::key("sample", Type::String, Dim::None, "",
                                   "The core: a sample.h5 written by a point_load run of the "
                                   "same fill (relative to the working directory).")),
      config::required(real_key("wob", Dim::Force, "",
                                "Weight on bit: the constant load pressing the bit down (> 0).")),
      real_key("rpm", Dim::AngularVelocity, "300rpm", "Bit speed (thesis: 300 rpm).", 0.0, 1e5),
      config::choice("bit", {"drag", "file"}, "drag",
                     "drag: the generated drag bit (bit_diameter, blades, ...); file: bit_file, "
                     "its z axis put on the core's axis and its lowest point bit_start above "
                     "the core's top."),
      config::existing_file("bit_file", "bit = file: the bit's STL (relative to the config)."),
      config::choice("bit_unit", {"m", "mm", "um"}, "m", "bit = file: the STL's length unit."),
      real_key("bit_diameter", Dim::Length, "0",
               "Diameter of the bit's face (0: 40 % of the core's).", 0.0, 1.0),
      config::key("blades", Type::Integer, Dim::None, "3", "Radial blades on the face.", 1, 64),
      real_key("blade_width", Dim::Length, "0", "Blade width (0: a third of a grain diameter).",
               0.0, 1.0),
      real_key("blade_height", Dim::Length, "0",
               "Blade height below the face (0: one grain "
               "diameter).",
               0.0, 1.0),
      real_key("bit_length", Dim::Length, "10mm", "Length of the bit's body above its face.", 1e-6,
               1.0),
      real_key("bit_mass", Dim::Mass, "0.1kg",
               "Mass of the moving bit and spindle: with the WoB constant it sets how fast the bit "
               "follows the rock (it bounces on it at the rock's stiffness).",
               1e-9, 1e6),
      real_key("bit_start", Dim::Length, "0",
               "Height of the blades' edges above the core's top at the start (0: a tenth of a "
               "grain diameter); below the top is an error.",
               -1.0, 1.0),
      real_key("target_depth", Dim::Length, "0",
               "The run ends when the bit has drilled this deep below the top (0: a quarter of the "
               "core's height).",
               0.0, 1.0),
      real_key("max_time", Dim::Time, "1s", "... or after this long.", 1e-9, 1e6),
      config::choice("fluid", {"dry", "film", "coupled"}, "dry",
                     "dry; film: the thesis' wet case without the fluid solver (ch. 11.3): a "
                     "lubricating film of film_thickness between the bit's face and the rock "
                     "resists the bit's advance by the Reynolds squeeze-film force of a disc, "
                     "3 pi mu R^4 v / (2 h^3), subtracted from the WoB; coupled: the grains in "
                     "pstac's fluid, coupled both ways ([grid], [fluid], [boundary], [coupling] "
                     "as in scenario coupled; the bit is not in the fluid)."),
      real_key("fluid_viscosity", Dim::Viscosity, "1e-3",
               "film: the fluid's viscosity mu in Pa s (water: "
               "1e-3).",
               0.0, 1e6),
      real_key(
          "film_thickness", Dim::Length, "0",
          "film: h, the film between face and rock (0: one grain diameter, the thesis' choice).",
          0.0, 1.0),
      real_key("wear_coefficient", Dim::None, "1e-3",
               "Archard's k for the bit's wear (0: none): volume k F_n s / H per contact.", 0.0,
               1.0),
      real_key("bit_hardness", Dim::Pressure, "10GPa", "H of the bit's surface (Archard).", 1e3,
               1e13),
      config::key("move_worn_vertices", Type::Bool, Dim::None, "false",
                  "true: at every time-series sample the bit's surface recedes by the wear so "
                  "far (each vertex against its normal by its triangles' worn volume over their "
                  "area); false: the wear is only recorded."),
      config::key("sleeve_material", Type::String, Dim::None, "vessel",
                  "Material of the sleeve and the floor that hold the core."),
      config::key("bit_material", Type::String, Dim::None, "bit", "Material of the bit."),
  };
}

namespace {

// The loaded core's extent over its bonded grains: lowest point, highest point, largest radius.
struct Extent {
  double bottom = 0.0, top = 0.0, radius = 0.0;
};

Extent core_extent(const dem::Solver& solver, const dem::BondSet& bonds, const Vec3& axis_point) {
  const std::unordered_set<std::int64_t> bonded = bonds.bonded_grains();
  const double inf = std::numeric_limits<double>::infinity();
  double v[3] = {-inf, -inf, 0.0}; // -bottom, top, radius: all maxima
  for (const std::int32_t i : solver.owned_indices()) {
    if (!bonded.count(solver.particles.gid[i])) continue;
    const Vec3& x = solver.particles.x[i];
    const double r = solver.particles.radius[i];
    v[0] = std::max(v[0], r - x.z);
    v[1] = std::max(v[1], x.z + r);
    v[2] = std::max(v[2], std::hypot(x.x - axis_point.x, x.y - axis_point.y) + r);
  }
  MPI_Allreduce(MPI_IN_PLACE, v, 3, MPI_DOUBLE, MPI_MAX, solver.comm());
  return {-v[0], v[1], v[2]};
}

} // namespace

long loose_grains(const dem::Solver& solver, const dem::BondSet& bonds) {
  const std::unordered_set<std::int64_t> bonded = bonds.bonded_grains();
  long n = 0;
  for (const std::int32_t i : solver.owned_indices()) n += !bonded.count(solver.particles.gid[i]);
  MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_LONG, MPI_SUM, solver.comm());
  return n;
}

namespace {

// bit = file: the STL with its z axis on the core's axis and its lowest point at `lowest`.
mesh::TriMesh file_bit(const config::Config& cfg, const Vec3& axis_point, double lowest,
                       MPI_Comm comm) {
  const std::string& file = cfg.string(kS, "bit_file");
  if (file.empty()) throw InputError(cfg.where(kS, "bit") + ": bit = file needs bit_file");
  const std::string& unit = cfg.string(kS, "bit_unit");
  mesh::StlReadOptions opt;
  opt.transform.scale = unit == "mm" ? 1e-3 : (unit == "um" ? 1e-6 : 1.0);
  mesh::StlReadResult r = mesh::read_stl(file, opt);
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0)
    for (const std::string& w : r.warnings) std::fprintf(stderr, "pstac: warning: %s\n", w.c_str());
  const Vec3 shift{axis_point.x, axis_point.y, lowest - r.mesh.lo().z};
  std::vector<Vec3> placed;
  for (const Vec3& v : r.mesh.vertices()) placed.push_back(v + shift);
  r.mesh.move_rigidly(placed);
  return std::move(r.mesh);
}

// The bit's largest distance from the axis: the radius of the hole it cuts (for the MSE).
double radial_extent(const mesh::TriMesh& m, const Vec3& axis_point) {
  double r = 0.0;
  for (const Vec3& v : m.vertices())
    r = std::max(r, std::hypot(v.x - axis_point.x, v.y - axis_point.y));
  return r;
}

void check_inputs(const config::Config& cfg, const DemSetup& dem) {
  if (cfg.real(kS, "wob") <= 0.0)
    throw InputError(fmt::format("{}: {:.4g} N does not press the bit onto the rock (a WoB <= 0 "
                                 "lifts it off): give a load > 0",
                                 cfg.where(kS, "wob"), cfg.real(kS, "wob")));
  if (!dem.bonds.set)
    throw InputError(cfg.where("bonds", "enabled") + ": drilling needs the core's bonds: enable "
                                                     "[bonds] (the sample brings them)");
  if (norm(dem.solver->settings().gravity) != 0.0)
    throw InputError(cfg.where("simulation", "gravity") +
                     ": drilling runs without gravity (the WoB is the load; the core is held by "
                     "its sleeve and floor): set gravity = 0, 0, 0");
  if (cfg.real(kS, "bit_start") < 0.0)
    throw InputError(fmt::format("{}: {:.4g} mm puts the bit's blades {:.4g} mm inside the rock "
                                 "(below the core's top face): the bit must start above it",
                                 cfg.where(kS, "bit_start"), cfg.real(kS, "bit_start") * 1e3,
                                 -cfg.real(kS, "bit_start") * 1e3));
  if (dem.solver->inserters().size() != 1)
    throw InputError(cfg.source_file() + ": drilling takes the one [insert.NAME] fill of the "
                                         "point_load run that made the sample");
}

} // namespace

DrillingSetup build_drilling(const config::Config& cfg, MPI_Comm comm) {
  DrillingSetup out;
  out.dem =
      build_dem(cfg, comm, {cfg.string(kS, "sleeve_material"), cfg.string(kS, "bit_material")});
  io::agree_on_input(comm, [&] { check_inputs(cfg, out.dem); });
  dem::Solver& solver = *out.dem.solver;
  out.dem.bonds.pending = false; // the sample brings its bonds
  const io::SampleGeometry core = load_sample(cfg, kS, solver);
  const dem::Inserter& fill = solver.inserters().front();
  const double d = fill.spec().sizes.max_diameter();
  const Extent e = core_extent(solver, *out.dem.bonds.set, core.base);
  out.loose_at_start = loose_grains(solver, *out.dem.bonds.set);
  out.rock_top = e.top;

  std::string error;
  try {
    const auto& mats = solver.materials();
    const int sleeve_mat =
        mats.index(cfg.string(kS, "sleeve_material"), cfg.where(kS, "sleeve_material"));
    const int bit_mat = mats.index(cfg.string(kS, "bit_material"), cfg.where(kS, "bit_material"));
    // The sleeve hugs the core's widest grain and rises above its top; the floor carries it.
    mesh::CylinderSpec sleeve;
    sleeve.base = {core.base.x, core.base.y, e.bottom - d};
    sleeve.radius = e.radius;
    sleeve.height = e.top - e.bottom + 2 * d;
    sleeve.n_theta = std::max(48, static_cast<int>(std::ceil(4.0 * M_PI * e.radius / d)));
    mesh::PlateSpec floor;
    floor.origin = {core.base.x - e.radius - d, core.base.y - e.radius - d, e.bottom};
    floor.u = {2 * (e.radius + d), 0.0, 0.0};
    floor.v = {0.0, 2 * (e.radius + d), 0.0};
    auto fixed = [] { return std::make_unique<mesh::ConstantMotion>(mesh::fixed_motion()); };
    mesh::add_mesh_body(solver, "sleeve", mesh::make_cylinder_inside(sleeve), sleeve_mat, fixed());
    mesh::add_mesh_body(solver, "floor", mesh::make_plate(floor), sleeve_mat, fixed());

    mesh::DragBitSpec bit;
    bit.diameter = cfg.real_or(kS, "bit_diameter", 0.8 * core.radius);
    bit.blades = static_cast<int>(cfg.integer(kS, "blades"));
    bit.blade_width = cfg.real_or(kS, "blade_width", d / 3.0);
    bit.blade_height = cfg.real_or(kS, "blade_height", d);
    bit.length = cfg.real(kS, "bit_length");
    const double start = cfg.user_set(kS, "bit_start") ? cfg.real(kS, "bit_start") : 0.1 * d;
    bit.face_center = {core.base.x, core.base.y, e.top + start + bit.blade_height};
    mesh::TriMesh bit_mesh;
    if (cfg.string(kS, "bit") == "file") {
      bit_mesh = file_bit(cfg, core.base, e.top + start, solver.comm());
      bit.face_center = {core.base.x, core.base.y, e.top + start};
      out.bit_radius = radial_extent(bit_mesh, core.base);
    } else {
      try {
        bit_mesh = mesh::make_drag_bit(bit);
      } catch (const InputError& err) {
        throw InputError(cfg.where(kS, "blades") + ": " + err.what());
      }
      out.bit_radius = 0.5 * bit.diameter;
    }
    out.wob = cfg.real(kS, "wob");
    out.omega = cfg.real(kS, "rpm");
    mesh::ForceMotionSpec f;
    f.axis = {0.0, 0.0, 1.0};
    f.origin = bit.face_center;
    f.applied_force = -out.wob;
    f.mass = cfg.real(kS, "bit_mass");
    f.omega = -out.omega; // clockwise seen from above, as a drill turns
    if (cfg.string(kS, "fluid") == "film") {
      // Reynolds' squeeze film of a disc of radius R at gap h: F = 3 pi mu R^4 v / (2 h^3).
      const double h = cfg.real_or(kS, "film_thickness", d);
      const double R = 0.5 * bit.diameter;
      out.film_damping =
          3.0 * M_PI * cfg.real(kS, "fluid_viscosity") * std::pow(R, 4) / (2.0 * h * h * h);
      f.damping = out.film_damping;
    }
    auto motion = std::make_unique<mesh::ForceMotion>(f);
    out.bit_motion = motion.get();
    out.bit = mesh::add_mesh_body(solver, "bit", std::move(bit_mesh), bit_mat, std::move(motion));
    out.bit->set_torque_point(bit.face_center);
    out.bit->enable_wear({cfg.real(kS, "wear_coefficient"), cfg.real(kS, "bit_hardness")});
    out.move_worn = cfg.boolean(kS, "move_worn_vertices");
    out.target_depth = cfg.real_or(kS, "target_depth", 0.25 * (e.top - e.bottom));
    const double given = cfg.real("simulation", "duration");
    out.dem.duration =
        given > 0.0 ? std::min(given, cfg.real(kS, "max_time")) : cfg.real(kS, "max_time");
  } catch (const InputError& err) { // the same on every rank: the extent is a reduction
    error = err.what();
  }
  io::throw_input_if_any_failed(error, comm);
  return out;
}

} // namespace pstac::scenarios
