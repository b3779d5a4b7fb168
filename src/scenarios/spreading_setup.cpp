#include "scenarios/spreading_setup.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "io/collective_error.hpp"
#include "mesh/generators.hpp"
#include "mesh/generators_solids.hpp"
#include "mesh/generators_spreader.hpp"
#include "mesh/height_map.hpp"
#include "mesh/height_probe.hpp"
#include "mesh/motion_program.hpp"
#include "mesh/stl_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <limits>

namespace pstac::scenarios {

namespace {

constexpr const char* kS = "spreading";

using config::Dim;
using config::Type;

using config::real_key;

} // namespace

void add_spreading_schema(config::Schema& schema) {
  // The pass sets the duration: [simulation] duration becomes an optional upper bound.
  make_duration_optional(schema, "spreading: 0 (default) runs to the end of the pass plus "
                                 "settle_after; a longer value runs on after that, a shorter one "
                                 "is an error.");
  auto& s = schema.section(kS);
  s.required = true;
  s.help = "One pass of a roller or blade over a substrate, and the spread layer's metrics "
           "(thesis eqs. 7.10-7.16). The powder supply is the config's [insert.NAME] sections "
           "(a heap in front of the spreader). Travel is along +x; see docs/spreading.md.";
  s.keys = {
      config::choice("spreader", {"roller", "blade"}, "roller", "The spreading tool."),
      config::required(config::key("spreader_material", Type::String, Dim::None, "",
                                   "Material of the spreader.")),
      config::required(config::key("substrate_material", Type::String, Dim::None, "",
                                   "Material of the substrate (the printed layer below).")),
      real_key("speed", Dim::Velocity, "100mm/s", "Translation speed U along +x.", 1e-9, 1e3),
      real_key("omega", Dim::AngularVelocity, "0",
               "Roller spin in the thesis' sign: seen from the side with the travel to the right "
               "and z up, > 0 turns anticlockwise (the roller's underside moves with the travel, "
               "'counter-rotating'), < 0 clockwise (it rolls like a wheel); the thesis' fig. 7.9 "
               "roller at -5 rad/s is clockwise.",
               -1e5, 1e5),
      real_key("gap", Dim::Length, "0.5mm",
               "Clearance between the spreader's lowest point and the substrate's mean height "
               "(the layer thickness set point).",
               0.0, 1.0),
      config::required(real_key("start_x", Dim::Length, "",
                                "x of the roller's axis (blade: its mid-thickness) at the start.")),
      config::required(real_key("end_x", Dim::Length, "", "... and at the end of the pass.")),
      real_key("start_time", Dim::Time, "0.1s",
               "When the pass starts: the supply is poured and settles before.", 0.0, 1e6),
      real_key("settle_after", Dim::Time, "0.05s",
               "Time after the pass before the layer is measured.", 0.0, 1e6),
      real_key("roller_diameter", Dim::Length, "10mm", "Roller diameter (thesis: 10 mm).", 1e-6,
               10),
      real_key("spreader_length", Dim::Length, "0",
               "Length across y (0: the domain's width plus 4 of the largest diameters each side; "
               "the thesis' roller is 70 mm).",
               0.0, 100.0),
      real_key("blade_thickness", Dim::Length, "1mm", "Blade thickness along x.", 1e-6, 1.0),
      real_key("blade_height", Dim::Length, "10mm", "Blade height.", 1e-6, 1.0),
      config::choice("blade_edge", {"flat", "round", "chamfer"}, "flat",
                     "Bottom edge of the blade: flat, round (half cylinder) or chamfer (leading "
                     "face cut back at chamfer_angle)."),
      real_key("chamfer_angle", Dim::Angle, "45deg", "blade_edge = chamfer: angle from horizontal.",
               1e-3, 1.57),
      config::choice("substrate", {"flat", "rough", "file", "heightmap"}, "flat",
                     "flat: the plane z = substrate_z; rough: a generated Gaussian surface of "
                     "RMS sq; file: an STL; heightmap: a CSV of x, y, z nodes."),
      real_key("substrate_z", Dim::Length, "0", "Mean height of flat and generated substrates."),
      real_key("substrate_x0", Dim::Length, "0",
               "Substrate extent along x (both 0: the domain's); across y it spans the domain.",
               -1e3, 1e3),
      real_key("substrate_x1", Dim::Length, "0", "See substrate_x0.", -1e3, 1e3),
      real_key("sq", Dim::Length, "0", "rough: RMS roughness Sq (thesis: 0, 46, 99 um).", 0.0, 1.0),
      real_key("correlation_length", Dim::Length, "0.5mm",
               "rough: correlation length of the heights.", 1e-9, 1.0),
      real_key("striation_wavelength", Dim::Length, "0",
               "rough: spacing of printed tracks along x (0: none).", 0.0, 1.0),
      real_key("striation_fraction", Dim::None, "0",
               "rough: fraction of the height variance in the tracks.", 0.0, 1.0),
      config::key("substrate_seed", Type::Integer, Dim::None, "1",
                  "rough: seed of the surface's random phases.", 0, 1e18),
      real_key("substrate_spacing", Dim::Length, "0",
               "rough: node spacing of the surface mesh (0: a quarter of correlation_length; each "
               "triangle is a candidate of the particles above it, so a finer mesh costs time).",
               0.0, 1.0),
      config::existing_file("substrate_file", "file: the substrate STL, relative to the config."),
      config::existing_file("heightmap_file",
                            "heightmap: CSV rows x, y, z (regular grid, periodic across y)."),
      config::choice("substrate_unit", {"m", "mm", "um"}, "m",
                     "file, heightmap: length unit of the numbers."),
      config::choice("supply", {"heap", "piston"}, "heap",
                     "heap: the [insert.NAME] powder lies on the substrate in front of the "
                     "spreader; piston: it fills a reservoir cut into the substrate between "
                     "piston_x0 and piston_x1, whose floor rises by `dose` before the pass."),
      real_key("piston_x0", Dim::Length, "0", "piston: reservoir extent along x, from.", -1e3, 1e3),
      real_key("piston_x1", Dim::Length, "0", "piston: ... to (snapped to the substrate's nodes).",
               -1e3, 1e3),
      real_key("piston_depth", Dim::Length, "3mm",
               "piston: depth of the reservoir's floor below substrate_z at the start.", 1e-6, 1.0),
      real_key("dose", Dim::Length, "1mm",
               "piston: rise of the floor before the pass. The spreader carries what rises above "
               "its lowest line, dose - gap (the deck around the reservoir is the substrate, the "
               "gap is measured from it).",
               0.0, 1.0),
      real_key("piston_start", Dim::Time, "0.05s", "piston: when the floor starts to rise.", 0.0,
               1e6),
      real_key("dose_time", Dim::Time, "20ms", "piston: how long the rise takes.", 1e-9, 1e6),
      config::required(real_key("sample_x0", Dim::Length, "", "Sampling region along x: from.")),
      config::required(real_key("sample_x1", Dim::Length, "", "... to.")),
      real_key("sample_y0", Dim::Length, "0", "Sampling region across y (both 0: the domain's)."),
      real_key("sample_y1", Dim::Length, "0", "See sample_y0."),
      real_key("profile_spacing", Dim::Length, "0",
               "Profilometer point spacing (0: a tenth of the smallest particle diameter).", 0.0,
               1.0),
  };
}

namespace {

struct Lane {
  double x0, x1, y0, y1, width;
  bool periodic_y;
};

double unit_of(const std::string& u) {
  return u == "mm" ? 1e-3 : (u == "um" ? 1e-6 : 1.0);
}

// The dosing reservoir of supply = piston, once placed on the substrate's nodes.
struct Reservoir {
  bool on = false;
  double x0 = 0.0, x1 = 0.0, floor_z = 0.0;
};

// The substrate as a height map (flat, rough, heightmap) or a mesh from an STL; with a piston
// supply, the reservoir's pit is cut into the map (its edges snapped to node columns).
mesh::TriMesh substrate_mesh(const config::Config& cfg, const Lane& lane, double margin,
                             SpreadingSetup& out, Reservoir& res, bool root) {
  const std::string& kind = cfg.string(kS, "substrate");
  const double z0 = cfg.real(kS, "substrate_z");
  mesh::HeightMap map;
  if (res.on && kind == "file")
    throw InputError(cfg.where(kS, "supply") + ": supply = piston needs a generated or "
                                               "height-map substrate (the reservoir is cut into "
                                               "it), not substrate = file");
  if (kind == "file") {
    if (!cfg.has(kS, "substrate_file") || cfg.string(kS, "substrate_file").empty())
      throw InputError(cfg.where(kS, "substrate") + ": substrate = file needs substrate_file");
    mesh::StlReadOptions opt;
    opt.transform.scale = unit_of(cfg.string(kS, "substrate_unit"));
    mesh::StlReadResult r = mesh::read_stl(cfg.string(kS, "substrate_file"), opt);
    if (root)
      for (const std::string& w : r.warnings)
        std::fprintf(stderr, "pstac: warning: [spreading] substrate_file: %s\n", w.c_str());
    return std::move(r.mesh);
  }
  if (kind == "heightmap") {
    if (!cfg.has(kS, "heightmap_file") || cfg.string(kS, "heightmap_file").empty())
      throw InputError(cfg.where(kS, "substrate") + ": substrate = heightmap needs heightmap_file");
    map = mesh::read_height_map_csv(cfg.string(kS, "heightmap_file"),
                                    unit_of(cfg.string(kS, "substrate_unit")));
    if (lane.periodic_y && std::fabs(map.period_y() - lane.width) > 1e-6 * lane.width)
      throw InputError(fmt::format(
          "{}: the height map repeats every {:.6g} m across y (ny dy) but the periodic domain "
          "is {:.6g} m wide; they must agree",
          cfg.where(kS, "heightmap_file"), map.period_y(), lane.width));
  } else if (kind == "rough" || res.on) { // a flat substrate with a pit needs nodes too
    mesh::RoughSurfaceSpec r;
    r.x0 = lane.x0;
    r.x1 = lane.x1;
    r.y0 = lane.y0;
    r.y1 = lane.y1;
    r.spacing = cfg.real_or(kS, "substrate_spacing", 0.25 * cfg.real(kS, "correlation_length"));
    r.sq = kind == "rough" ? cfg.real(kS, "sq") : 0.0;
    r.correlation_length = cfg.real(kS, "correlation_length");
    r.striation_wavelength = cfg.real(kS, "striation_wavelength");
    r.striation_fraction = cfg.real(kS, "striation_fraction");
    r.seed = static_cast<std::uint64_t>(cfg.integer(kS, "substrate_seed"));
    try {
      map = mesh::rough_height_map(r);
    } catch (const InputError& e) {
      throw InputError(cfg.where(kS, "substrate") + ": " + e.what());
    }
    out.sq_target = r.sq;
    for (double& z : map.z) z += z0;
  } else {
    map = mesh::flat_height_map(lane.x0, lane.x1, lane.y0, lane.y1, z0);
  }
  out.sq_measured = mesh::rms_roughness(map);
  if (!res.on) return mesh::height_map_mesh(map, margin);
  mesh::HeightMapPit pit;
  pit.i0 = static_cast<int>(std::lround((res.x0 - map.x0) / map.dx));
  pit.i1 = static_cast<int>(std::lround((res.x1 - map.x0) / map.dx));
  res.x0 = map.x0 + pit.i0 * map.dx;
  res.x1 = map.x0 + pit.i1 * map.dx;
  pit.bottom_z = res.floor_z - margin; // below the floor's start, which closes the pit
  if (!(pit.i0 > 0 && pit.i1 > pit.i0 && pit.i1 < map.nx - 1))
    throw InputError(cfg.where(kS, "piston_x0") + ": the reservoir (piston_x0..piston_x1) must "
                                                  "lie inside the substrate, with substrate on "
                                                  "both sides");
  try {
    return mesh::height_map_mesh(map, margin, &pit);
  } catch (const InputError& e) {
    throw InputError(cfg.where(kS, "piston_depth") + ": " + e.what());
  }
}

void check_supply(const config::Config& cfg, const dem::Solver& solver, double lo_x, double hi_x,
                  double lo_z, double hi_z, double gap) {
  for (const auto& ins : solver.inserters()) {
    const dem::Region& r = ins.spec().region;
    if (r.lo.x < hi_x && r.hi.x > lo_x && r.lo.z < hi_z && r.hi.z > lo_z)
      throw InputError(fmt::format(
          "{}: [insert.{}] fills x {:.4g}..{:.4g} mm, z {:.4g}..{:.4g} mm, where the spreader "
          "stands at the start (x {:.4g}..{:.4g} mm, z {:.4g}..{:.4g} mm): the spreader would "
          "start inside the powder; move the supply in front of it (larger x) or start_x back",
          cfg.source_file(), ins.spec().name, r.lo.x * 1e3, r.hi.x * 1e3, r.lo.z * 1e3,
          r.hi.z * 1e3, lo_x * 1e3, hi_x * 1e3, lo_z * 1e3, hi_z * 1e3));
    const double dmin = ins.spec().sizes.min_diameter();
    if (gap < dmin)
      throw InputError(fmt::format("{}: the gap ({:.4g} um) is smaller than the smallest "
                                   "particle of [insert.{}] ({:.4g} um): no particle could pass "
                                   "under the spreader",
                                   cfg.where(kS, "gap"), gap * 1e6, ins.spec().name, dmin * 1e6));
  }
}

// The first NaN of a probed map, as a sentence; empty when there is none.
std::string first_hole(const dem::ProfileGrid& g, const std::vector<double>& h) {
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      if (std::isnan(h[static_cast<std::size_t>(j) * g.nx + i]))
        return fmt::format("x = {:.4g} mm, y = {:.4g} mm", g.x(i) * 1e3, g.y(j) * 1e3);
  return "";
}

// The substrate, the spreader and the checks, on one rank; the same on every rank.
// The sampling region's profilometer points and the substrate under them, probed once: holes
// are errors.
void sampling_region(const config::Config& cfg, const Lane& lane, const mesh::TriMesh& sub,
                     double dmin, SpreadingSetup& out) {
  double sy0 = cfg.real(kS, "sample_y0"), sy1 = cfg.real(kS, "sample_y1");
  if (sy0 == 0.0 && sy1 == 0.0) {
    sy0 = lane.y0;
    sy1 = lane.y1;
  }
  const double sx0 = cfg.real(kS, "sample_x0"), sx1 = cfg.real(kS, "sample_x1");
  if (!(sx1 > sx0) || !(sy1 > sy0))
    throw InputError(cfg.where(kS, "sample_x1") + ": the sampling region needs sample_x1 > "
                                                  "sample_x0 and sample_y1 > sample_y0");
  const Vec3 slo = sub.lo(), shi = sub.hi();
  if (sx0 < slo.x - 1e-12 || sx1 > shi.x + 1e-12 || sy0 < std::max(slo.y, lane.y0) - 1e-12 ||
      sy1 > std::min(shi.y, lane.y1) + 1e-12)
    throw InputError(fmt::format(
        "{}: the sampling region x {:.4g}..{:.4g} mm, y {:.4g}..{:.4g} mm is not on the "
        "substrate (x {:.4g}..{:.4g} mm, y {:.4g}..{:.4g} mm inside the domain)",
        cfg.where(kS, "sample_x0"), sx0 * 1e3, sx1 * 1e3, sy0 * 1e3, sy1 * 1e3, slo.x * 1e3,
        shi.x * 1e3, std::max(slo.y, lane.y0) * 1e3, std::min(shi.y, lane.y1) * 1e3));
  const double spacing = cfg.real_or(kS, "profile_spacing", 0.1 * dmin);
  const double period = lane.periodic_y ? lane.width : 0.0;
  out.grid = dem::ProfileGrid::covering(sx0, sx1, sy0, sy1, spacing, period);
  out.base = mesh::surface_heights(sub, out.grid);
  if (const std::string hole = first_hole(out.grid, out.base); !hole.empty())
    throw InputError(cfg.where(kS, "substrate") +
                     ": the substrate has a hole under the "
                     "sampling region (no surface at " +
                     hole + ")");
}

// The spreader's mesh at its start (roller or blade), the pass's extent and speed in `out`.
struct Tool {
  mesh::TriMesh mesh;
  Vec3 origin; // the axis (roller) or the bottom line's middle (blade)
  double bottom = 0.0, top = 0.0;
};
Tool spreader_at_start(const config::Config& cfg, const Lane& lane, double margin, double dmax,
                       SpreadingSetup& out) {
  out.speed = cfg.real(kS, "speed");
  out.omega = cfg.real(kS, "omega");
  out.x_start = cfg.real(kS, "start_x");
  out.x_end = cfg.real(kS, "end_x");
  if (!(out.x_end > out.x_start))
    throw InputError(cfg.where(kS, "end_x") + ": the pass runs along +x: end_x must be larger "
                                              "than start_x");
  const double gap = cfg.real(kS, "gap");
  const double length = cfg.real_or(kS, "spreader_length", lane.width + 2 * margin);
  const double yc = 0.5 * (lane.y0 + lane.y1), bottom = out.surface_z + gap;
  Tool tool;
  tool.bottom = bottom;
  if (cfg.string(kS, "spreader") == "roller") {
    mesh::RollerSpec r;
    r.diameter = cfg.real(kS, "roller_diameter");
    r.length = length;
    r.center = {out.x_start, yc, bottom + 0.5 * r.diameter};
    // Facets about one particle diameter long: the facets' sagitta d² / (4 D) stays below 1 %
    // of d for any roller wider than 25 d.
    r.n_theta = std::max(48, static_cast<int>(std::ceil(M_PI * r.diameter / dmax)));
    // One cell along the axis: a facet is exact along its length, and long facets keep each
    // particle's candidate list to the few strips beside it (the GPU tests every triangle).
    r.n_length = 1;
    tool.mesh = mesh::make_roller(r);
    tool.origin = r.center;
    out.half_width = 0.5 * r.diameter;
    tool.top = bottom + r.diameter;
  } else {
    if (out.omega != 0.0)
      throw InputError(cfg.where(kS, "omega") + ": a blade does not spin; omega must be 0");
    mesh::BladeSpec b;
    b.bottom_center = {out.x_start, yc, bottom};
    b.thickness = cfg.real(kS, "blade_thickness");
    b.height = cfg.real(kS, "blade_height");
    b.length = length;
    const std::string& e = cfg.string(kS, "blade_edge");
    b.edge = e == "round" ? mesh::BladeEdge::Round
                          : (e == "chamfer" ? mesh::BladeEdge::Chamfer : mesh::BladeEdge::Flat);
    b.chamfer_angle = cfg.real(kS, "chamfer_angle");
    try {
      tool.mesh = mesh::make_blade(b);
    } catch (const InputError& err) {
      throw InputError(cfg.where(kS, "blade_edge") + ": " + err.what());
    }
    tool.origin = b.bottom_center;
    out.half_width = 0.5 * b.thickness;
    tool.top = bottom + b.height;
  }
  return tool;
}

// The reservoir's floor: a plate between the pit's walls, rising by the dose.
void add_piston(const config::Config& cfg, const Lane& lane, double margin, const Reservoir& res,
                int material, dem::Solver& solver, MPI_Comm comm) {
  const auto& mats = solver.materials();
  const double skin = solver.settings().skin;
  mesh::PlateSpec plate;
  const double y0 = lane.y0 - (lane.periodic_y ? margin : 0.0);
  const double y1 = lane.y1 + (lane.periodic_y ? margin : 0.0);
  plate.origin = {res.x0, y0, res.floor_z};
  plate.u = {res.x1 - res.x0, 0.0, 0.0};
  plate.v = {0.0, y1 - y0, 0.0};
  const double t0 = cfg.real(kS, "piston_start"), dt = cfg.real(kS, "dose_time");
  auto lift = std::make_unique<mesh::ProgramMotion>(Vec3{0.0, 0.0, 1.0}, plate.origin);
  lift->append({t0, t0 + dt, cfg.real(kS, "dose") / dt, 0.0});
  solver.add_contributor(std::make_unique<mesh::MeshBody>(
      "piston", mesh::make_plate(plate), material, std::move(lift), mats, skin, comm));
}

void build_bodies_here(const config::Config& cfg, MPI_Comm comm, SpreadingSetup& out) {
  dem::Solver& solver = *out.dem.solver;
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const Vec3 dlo = cfg.vec3("domain", "lo"), dhi = cfg.vec3("domain", "hi");
  Lane lane{dlo.x, dhi.x,         dlo.y,
            dhi.y, dhi.y - dlo.y, cfg.string("domain", "periodic").find('y') != std::string::npos};
  if (cfg.real(kS, "substrate_x0") != 0.0 || cfg.real(kS, "substrate_x1") != 0.0) {
    lane.x0 = cfg.real(kS, "substrate_x0");
    lane.x1 = cfg.real(kS, "substrate_x1");
    if (!(lane.x1 > lane.x0))
      throw InputError(cfg.where(kS, "substrate_x1") + ": must be larger than substrate_x0");
  }
  double dmax = 0.0, dmin = std::numeric_limits<double>::infinity();
  for (const auto& ins : solver.inserters()) {
    dmax = std::max(dmax, ins.spec().sizes.max_diameter());
    dmin = std::min(dmin, ins.spec().sizes.min_diameter());
  }
  if (solver.inserters().empty())
    throw InputError(cfg.source_file() + ": spreading needs a powder supply: an [insert.NAME] "
                                         "section in front of the spreader");
  const double margin = 4.0 * dmax;

  // Substrate.
  const auto& mats = solver.materials();
  const int sub_mat =
      mats.index(cfg.string(kS, "substrate_material"), cfg.where(kS, "substrate_material"));
  const int spr_mat =
      mats.index(cfg.string(kS, "spreader_material"), cfg.where(kS, "spreader_material"));
  Reservoir res;
  res.on = cfg.string(kS, "supply") == "piston";
  res.x0 = cfg.real(kS, "piston_x0");
  res.x1 = cfg.real(kS, "piston_x1");
  res.floor_z = cfg.real(kS, "substrate_z") - cfg.real(kS, "piston_depth");
  if (res.on && !(res.x1 > res.x0))
    throw InputError(cfg.where(kS, "piston_x1") + ": supply = piston needs piston_x1 > "
                                                  "piston_x0 (the reservoir)");
  mesh::TriMesh sub =
      substrate_mesh(cfg, lane, lane.periodic_y ? margin : 0.0, out, res, rank == 0);
  out.surface_z = cfg.string(kS, "substrate") == "file" ? 0.0 : cfg.real(kS, "substrate_z");

  sampling_region(cfg, lane, sub, dmin, out);
  Tool tool = spreader_at_start(cfg, lane, margin, dmax, out);
  const double sx0 = out.grid.x0, sx1 = out.grid.x0 + out.grid.nx * out.grid.dx;
  if (out.x_end + out.half_width < sx1)
    throw InputError(fmt::format("{}: the pass ends at x = {:.4g} mm, before the far end of the "
                                 "sampling region ({:.4g} mm): the heap would be measured",
                                 cfg.where(kS, "end_x"), out.x_end * 1e3, sx1 * 1e3));
  check_supply(cfg, solver, out.x_start - out.half_width, out.x_start + out.half_width, tool.bottom,
               tool.top, cfg.real(kS, "gap"));

  if (res.on && !(res.x0 > out.x_start + out.half_width && res.x1 < sx0))
    throw InputError(fmt::format("{}: the reservoir (x {:.4g}..{:.4g} mm) must lie between the "
                                 "spreader's start (its front at {:.4g} mm) and the sampling "
                                 "region ({:.4g} mm)",
                                 cfg.where(kS, "piston_x0"), res.x0 * 1e3, res.x1 * 1e3,
                                 (out.x_start + out.half_width) * 1e3, sx0 * 1e3));
  out.start_time = cfg.real(kS, "start_time");
  const double dose_end = cfg.real(kS, "piston_start") + cfg.real(kS, "dose_time");
  if (res.on && dose_end > out.start_time + 1e-12)
    throw InputError(fmt::format("{}: the dose ends at t = {:.4g} s (piston_start + "
                                 "dose_time), after the pass starts",
                                 cfg.where(kS, "start_time"), dose_end));
  out.pass_end = out.start_time + (out.x_end - out.x_start) / out.speed;
  // The thesis' ω > 0 turns anticlockwise seen from -y (x right, z up): about -y.
  auto program =
      std::make_unique<mesh::ProgramMotion>(Vec3{0.0, -1.0, 0.0}, tool.origin, Vec3{1.0, 0.0, 0.0});
  program->append({out.start_time, out.pass_end, out.speed, out.omega});
  const double skin = solver.settings().skin;
  auto sub_body = std::make_unique<mesh::MeshBody>(
      "substrate", std::move(sub), sub_mat,
      std::make_unique<mesh::ConstantMotion>(mesh::fixed_motion()), mats, skin, comm);
  auto tool_body = std::make_unique<mesh::MeshBody>("spreader", std::move(tool.mesh), spr_mat,
                                                    std::move(program), mats, skin, comm);
  out.substrate = sub_body.get();
  out.spreader = tool_body.get();
  solver.add_contributor(std::move(sub_body));
  solver.add_contributor(std::move(tool_body));
  if (res.on) add_piston(cfg, lane, margin, res, sub_mat, solver, comm);
  const double needed = out.pass_end + cfg.real(kS, "settle_after");
  const double given = cfg.real("simulation", "duration");
  if (given > 0.0 && given < needed - 1e-12)
    throw InputError(fmt::format("{}: {:.4g} s ends before the pass and settle_after do "
                                 "({:.4g} s); leave it 0",
                                 cfg.where("simulation", "duration"), given, needed));
  out.dem.duration = std::max(given, needed);
}

} // namespace

// The set-up depends only on the config and the files it names, so every rank fails alike;
// the agreement prints the error once and lets every rank exit (as build_dem does).
SpreadingSetup build_spreading(const config::Config& cfg, MPI_Comm comm) {
  SpreadingSetup out;
  out.dem = build_dem(cfg, comm,
                      {cfg.string(kS, "spreader_material"), cfg.string(kS, "substrate_material")});
  io::agree_on_input(comm, [&] { build_bodies_here(cfg, comm, out); });
  return out;
}

} // namespace pstac::scenarios
