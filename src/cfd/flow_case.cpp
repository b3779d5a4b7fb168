#include "cfd/flow_case.hpp"

#include "cfd/grid_loops.hpp"
#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "mesh/mesh_setup.hpp"
#include "mesh/stl_io.hpp"

#include <limits>

namespace pstac::cfd {

namespace {

using config::choice;
using config::Dim;
using config::key;
using config::real_key;
using config::required;
using config::Type;

constexpr double kInf = std::numeric_limits<double>::infinity();
const char* kAxis[3] = {"x", "y", "z"};
const char* kSide[2] = {"lo", "hi"};

} // namespace

void add_flow_schema(config::Schema& s) {
  auto& grid = s.section("grid");
  grid.required = true;
  grid.help = "The staggered (MAC) fluid grid: box, cells and grading per axis.";
  grid.keys = {
      key("dims", Type::Integer, Dim::None, "2",
          "2 or 3. In 2D the z axis has one cell (its thickness scales areas only) and no w.", 2,
          3),
      required(key("lo", Type::Vec3, Dim::Length, "", "Lower corner of the fluid box.")),
      required(key("hi", Type::Vec3, Dim::Length, "", "Upper corner of the fluid box.")),
      key("patch_cells", Type::Integer, Dim::None, "16",
          "Cells per patch (the blocks the ranks own) along each axis, at least.", 2, 1e6),
  };
  for (int a = 0; a < 3; ++a) {
    const std::string x = kAxis[a];
    grid.keys.push_back(key("cells_" + x, Type::Integer, Dim::None, a == 2 ? "1" : "32",
                            "Cells along " + x + (a == 2 ? " (ignored in 2D)." : "."), 1, 1e8));
    grid.keys.push_back(choice("grading_" + x, {"uniform", "geometric", "tanh", "core"}, "uniform",
                               "Cell sizes along " + x +
                                   ": uniform, geometric (each cell stretch_" + x +
                                   " times the one before), tanh stretching, or core (cells_" + x +
                                   " uniform cells from core_lo_" + x + " to core_hi_" + x +
                                   ", then growing by stretch_" + x + " out to the box)."));
    grid.keys.push_back(
        real_key("core_lo_" + x, Dim::Length, "0", "core: start of the uniform core."));
    grid.keys.push_back(
        real_key("core_hi_" + x, Dim::Length, "0", "core: end of the uniform core."));
    grid.keys.push_back(real_key("stretch_" + x, Dim::None, "1",
                                 "geometric: width ratio of neighbouring cells; tanh: beta "
                                 "(larger packs the small cells more tightly).",
                                 0.0, 100.0));
    grid.keys.push_back(
        choice("cluster_" + x, {"both", "low", "high"}, "both",
               "Where the small cells are: at both ends, the low or the high end."));
  }
  auto& fluid = s.section("fluid");
  fluid.help = "The fluid: Newtonian, incompressible.";
  fluid.keys = {
      real_key("density", Dim::Density, "1000", "Density rho.", 0.0, kInf),
      real_key("viscosity", Dim::Viscosity, "1e-3", "Dynamic viscosity mu (water: 1 mPa.s).", 0.0,
               kInf),
      key("gravity", Type::Vec3, Dim::Acceleration, "(0, 0, 0)", "Body force per unit mass."),
  };
  auto& b = s.section("boundary");
  b.help = "Each side of the box: wall (velocity: its motion), inflow (velocity, profile), "
           "outflow (zero gradient, p = 0), symmetry (free slip) or periodic (both sides of "
           "the axis).";
  for (int a = 0; a < 3; ++a)
    for (int h = 0; h < 2; ++h) {
      const std::string side = std::string(kAxis[a]) + "_" + kSide[h];
      b.keys.push_back(choice(side, {"wall", "inflow", "outflow", "symmetry", "periodic"}, "wall",
                              "Condition on the " + side + " side."));
      b.keys.push_back(key(side + "_velocity", Type::Vec3, Dim::Velocity, "(0, 0, 0)",
                           "wall: its velocity (the tangential part moves the fluid); inflow: "
                           "the inflow velocity (the peak for a parabolic profile)."));
      b.keys.push_back(choice(side + "_profile", {"uniform", "parabolic"}, "uniform",
                              "inflow: uniform, or parabolic across the side (0 at its edges)."));
    }
  auto& c = s.section("cfd");
  c.help = "Time stepping of the projection method and the pressure solve.";
  c.keys = {
      required(real_key("end_time", Dim::Time, "", "Simulated time to reach.", 0.0, kInf)),
      real_key("dt", Dim::Time, "0",
               "Fixed time step (0: the explicit scheme's stable step times safety, every step).",
               0.0, kInf),
      real_key("safety", Dim::None, "0.5", "Share of the stable time step taken.", 1e-3, 1.0),
      config::choice("time_scheme", {"auto", "ab2", "euler"}, "auto",
                     "Explicit momentum terms: forward Euler (limited by 2 nu / |u|^2 too), "
                     "Adams-Bashforth 2 (half Euler's viscous limit), or auto: each step the "
                     "one that allows the longer step."),
      real_key("upwind", Dim::None, "0",
               "Share of first-order upwinding blended into the central convection (0-1).", 0.0,
               1.0),
      real_key("steady_tolerance", Dim::Acceleration, "0",
               "Stop when max |u(n+1) - u(n)| / dt falls below this (0: run to end_time).", 0.0,
               kInf),
      key("max_steps", Type::Integer, Dim::None, "0", "Stop after this many steps (0: no limit).",
          0, 1e12),
      real_key("pressure_rtol", Dim::None, "1e-8", "Relative tolerance of the pressure solve.",
               1e-14, 0.1),
      key("petsc_options", Type::String, Dim::None, "",
          "PETSc options for the pressure solve (e.g. -pc_type hypre -ksp_monitor); the "
          "command line's PETSc options override them."),
      key("initial_velocity", Type::Vec3, Dim::Velocity, "(0, 0, 0)", "Uniform initial velocity."),
      key("forcing_iterations", Type::Integer, Dim::None, "1",
          "Direct-forcing passes per step for immersed bodies (more: tighter no-slip).", 1, 20),
      real_key("reference_speed", Dim::Velocity, "0",
               "U of the force coefficients c = 2 F / (rho U^2 D [L_z]) in the time series (0: "
               "none).",
               0.0, kInf),
      real_key("reference_length", Dim::Length, "0",
               "D of the force coefficients (the cylinder's or sphere's diameter).", 0.0, kInf),
  };
  auto& body = s.section("body");
  body.family = true;
  body.help = "An immersed rigid body [body.NAME]: direct forcing through markers on its surface; "
              "its force and torque go to the time series.";
  body.keys = {
      choice("shape", {"cylinder", "sphere", "mesh"}, "cylinder",
             "cylinder (axis along z, through the whole box), sphere, or mesh (an STL surface; "
             "in 2D it must span the box's thickness)."),
      required(key("centre", Type::Vec3, Dim::Length, "",
                   "Centre (on the axis for a cylinder; a mesh's reference point for its motion "
                   "and torque).")),
      real_key("radius", Dim::Length, "0", "Radius (cylinder, sphere).", 0.0, kInf),
      key("mesh", Type::Path, Dim::None, "", "mesh: the STL file (its coordinates as they are)."),
      real_key("marker_spacing", Dim::None, "1", "Distance between markers, in cell widths.", 0.2,
               3.0),
      real_key("marker_retraction", Dim::None, "0.3",
               "Markers this many cell widths inside the surface: the diffuse forcing makes a "
               "body act larger by about that much (Breugem 2012 found 0.3 for this kernel).",
               0.0, 1.0),
  };
  // Bodies move as pstac's meshes do ([mesh.NAME] keys; origin defaults to the centre).
  for (const config::KeySpec& k : mesh::motion_keys()) body.keys.push_back(k);
  auto& point = s.section("point");
  point.family = true;
  point.help = "A probe point [point.NAME]: pressure and velocity there in the time series.";
  point.keys = {required(key("at", Type::Vec3, Dim::Length, "", "Where."))};
  auto& line = s.section("line");
  line.family = true;
  line.help = "A probe line [line.NAME]: velocity and pressure at evenly spaced points, written to "
              "line_NAME.csv at the end.";
  line.keys = {
      required(key("start", Type::Vec3, Dim::Length, "", "First point.")),
      required(key("end", Type::Vec3, Dim::Length, "", "Last point.")),
      key("points", Type::Integer, Dim::None, "101", "Number of points.", 2, 1e7),
  };
}

namespace {

// The body's motion, its axis through `origin` (default: the body's centre); a 2D body has to
// stay in its plane. motion = force: pushed along axis by applied_force and the fluid's load,
// its weight from the fluid's gravity (the fluid's pressure gives the buoyancy).
std::shared_ptr<mesh::Motion> body_motion(const config::Config& cfg, const std::string& sec,
                                          const Vec3& centre, int dims, const Vec3& gravity) {
  const std::string kind = cfg.string(sec, "motion");
  if (kind == "force") {
    if (dims == 2 && (cfg.vec3(sec, "axis").z != 0.0 || cfg.real(sec, "omega") != 0.0))
      throw InputError(cfg.where(sec, "axis") +
                       ": in 2D a force-controlled body travels along an axis in the xy plane, "
                       "without spin (omega = 0)");
    const Vec3 origin = cfg.user_set(sec, "origin") ? cfg.vec3(sec, "origin") : centre;
    return mesh::read_motion(cfg, sec, gravity, origin);
  }
  if (dims == 2 && kind != "fixed") {
    const Vec3 axis = cfg.vec3(sec, "axis");
    if (axis.x != 0.0 || axis.y != 0.0)
      throw InputError(cfg.where(sec, "axis") + ": in 2D a body turns about z only");
    for (const char* k : {"velocity", "direction"})
      if (cfg.vec3(sec, k).z != 0.0)
        throw InputError(cfg.where(sec, k) + ": in 2D a body moves in the xy plane only");
  }
  const Vec3 origin = cfg.user_set(sec, "origin") ? cfg.vec3(sec, "origin") : centre;
  return mesh::read_motion(cfg, sec, Vec3{}, origin);
}

} // namespace

FlowCase read_flow_case(const config::Config& cfg) {
  FlowCase fc;
  fc.dims = static_cast<int>(cfg.integer("grid", "dims"));
  const Vec3 lo = cfg.vec3("grid", "lo"), hi = cfg.vec3("grid", "hi");
  fc.patch_cells = static_cast<int>(cfg.integer("grid", "patch_cells"));
  for (int a = 0; a < 3; ++a) {
    const std::string x = kAxis[a];
    AxisSpec& s = fc.axes[a];
    s.lo = comp(lo, a);
    s.hi = comp(hi, a);
    if (!(s.hi > s.lo))
      throw InputError(cfg.where("grid", "hi") + ": hi must exceed lo along " + x);
    s.cells = static_cast<int>(cfg.integer("grid", "cells_" + x));
    s.grading = grading_from_name(cfg.string("grid", "grading_" + x));
    s.stretch = cfg.real("grid", "stretch_" + x);
    s.cluster = cluster_from_name(cfg.string("grid", "cluster_" + x));
    s.core_lo = cfg.real("grid", "core_lo_" + x);
    s.core_hi = cfg.real("grid", "core_hi_" + x);
    const bool flat = fc.dims == 2 && a == 2;
    if (!flat && s.cells < 2)
      throw InputError(cfg.where("grid", "cells_" + x) + ": at least 2 cells (the ghost layers)");
    // A grading that collapses or inverts cells, named by the key that sets its strength.
    if (!flat && s.grading != Grading::Core)
      (void)face_coordinates(s, cfg.where("grid", "stretch_" + x));
    if (!flat && s.grading == Grading::Core) {
      if (!(s.core_lo >= s.lo && s.core_hi <= s.hi && s.core_hi > s.core_lo))
        throw InputError(cfg.where("grid", "core_hi_" + x) + ": the uniform core [" +
                         std::to_string(s.core_lo) + ", " + std::to_string(s.core_hi) +
                         "] must lie inside the box along " + x + " and be longer than 0");
      if (!(s.stretch >= 1.0))
        throw InputError(cfg.where("grid", "stretch_" + x) +
                         ": a core grading grows the cells outside the core: stretch >= 1");
    }
    if (s.grading == Grading::Geometric && s.stretch == 1.0) s.grading = Grading::Uniform;
    if (s.grading == Grading::Tanh && !(s.stretch > 0.0))
      throw InputError(cfg.where("grid", "stretch_" + x) + ": tanh grading needs stretch > 0");
  }
  for (int a = 0; a < 3; ++a)
    for (int h = 0; h < 2; ++h) {
      const std::string side = std::string(kAxis[a]) + "_" + kSide[h];
      Side& sd = fc.bc.side[a][h];
      sd.kind = side_kind_from_name(cfg.string("boundary", side));
      sd.velocity = cfg.vec3("boundary", side + "_velocity");
      sd.profile = cfg.string("boundary", side + "_profile") == "parabolic" ? Profile::Parabolic
                                                                            : Profile::Uniform;
      if (sd.kind == SideKind::Wall && std::fabs(comp(sd.velocity, a)) > 0.0)
        throw InputError(cfg.where("boundary", side + "_velocity") +
                         ": a wall moves along itself only; its normal velocity must be 0 (use "
                         "inflow for flow through the side)");
    }
  for (int a = 0; a < fc.dims; ++a) {
    const bool p0 = fc.bc.side[a][0].kind == SideKind::Periodic;
    const bool p1 = fc.bc.side[a][1].kind == SideKind::Periodic;
    if (p0 != p1)
      throw InputError(cfg.where("boundary", std::string(kAxis[a]) + (p0 ? "_lo" : "_hi")) +
                       ": periodic needs both sides of the axis periodic (set " + kAxis[a] +
                       (p0 ? "_hi" : "_lo") + " = periodic too)");
    fc.periodic[a] = p0;
  }
  fc.density = cfg.real("fluid", "density");
  if (!(fc.density > 0.0)) throw InputError(cfg.where("fluid", "density") + ": must be > 0");
  const double mu = cfg.real("fluid", "viscosity");
  if (!(mu > 0.0)) throw InputError(cfg.where("fluid", "viscosity") + ": must be > 0");
  fc.settings.momentum.nu = mu / fc.density;
  fc.settings.density = fc.density;
  fc.settings.momentum.acceleration = cfg.vec3("fluid", "gravity");
  fc.settings.momentum.upwind = cfg.real("cfd", "upwind");
  fc.settings.safety = cfg.real("cfd", "safety");
  const std::string scheme = cfg.string("cfd", "time_scheme");
  fc.settings.scheme = scheme == "ab2"     ? FlowSettings::Scheme::AB2
                       : scheme == "euler" ? FlowSettings::Scheme::Euler
                                           : FlowSettings::Scheme::Auto;
  fc.settings.rtol = cfg.real("cfd", "pressure_rtol");
  fc.settings.petsc_options = cfg.string("cfd", "petsc_options");
  fc.settings.initial_velocity = cfg.vec3("cfd", "initial_velocity");
  fc.end_time = cfg.real("cfd", "end_time");
  fc.fixed_dt = cfg.real("cfd", "dt");
  fc.steady_tolerance = cfg.real("cfd", "steady_tolerance");
  fc.max_steps = cfg.integer("cfd", "max_steps");
  fc.field_interval = cfg.real("output", "field_interval");
  fc.progress_interval = cfg.real("output", "progress_interval");
  for (const std::string& name : cfg.instances("line")) {
    const std::string sec = "line." + name;
    fc.lines.push_back({name, cfg.vec3(sec, "start"), cfg.vec3(sec, "end"),
                        static_cast<int>(cfg.integer(sec, "points"))});
  }
  for (const std::string& name : cfg.instances("body")) {
    const std::string sec = "body." + name;
    BodySpec b;
    b.name = name;
    b.shape = cfg.string(sec, "shape");
    b.centre = cfg.vec3(sec, "centre");
    b.radius = cfg.real(sec, "radius");
    if (b.shape == "mesh") {
      if (!cfg.has(sec, "mesh") || cfg.string(sec, "mesh").empty())
        throw InputError(cfg.where(sec, "shape") + ": shape = mesh needs mesh = FILE.stl");
      b.mesh = cfg.string(sec, "mesh");
    } else if (!(b.radius > 0.0)) {
      throw InputError(cfg.where(sec, "radius") + ": must be > 0");
    }
    b.motion = body_motion(cfg, sec, b.centre, fc.dims, fc.settings.momentum.acceleration);
    b.spacing = cfg.real(sec, "marker_spacing");
    b.retraction = cfg.real(sec, "marker_retraction");
    for (int a = 0; a < fc.dims; ++a)
      if (comp(b.centre, a) - b.radius < fc.axes[a].lo ||
          comp(b.centre, a) + b.radius > fc.axes[a].hi)
        throw InputError(cfg.where(sec, "centre") + ": the body reaches outside the fluid box");
    if (fc.dims == 2 && b.shape == "sphere")
      throw InputError(cfg.where(sec, "shape") + ": a sphere needs [grid] dims = 3");
    fc.bodies.push_back(b);
  }
  for (const std::string& name : cfg.instances("point"))
    fc.points.push_back({name, cfg.vec3("point." + name, "at")});
  fc.settings.forcing_iterations = static_cast<int>(cfg.integer("cfd", "forcing_iterations"));
  fc.reference_speed = cfg.real("cfd", "reference_speed");
  fc.reference_length = cfg.real("cfd", "reference_length");
  return fc;
}

std::vector<ImmersedBody> make_bodies(const FlowCase& fc, const FluidGrid& grid) {
  std::vector<ImmersedBody> out;
  for (const BodySpec& b : fc.bodies) {
    // The cell width at the centre (the grid should be uniform around the body).
    double h = 0.0;
    for (int a = 0; a < grid.dims(); ++a) {
      int i = 0;
      while (i + 1 < grid.cells(a) && grid.face(a, i + 1) <= comp(b.centre, a)) ++i;
      h = std::max(h, grid.width(a, i));
    }
    const double length = grid.hi(2) - grid.lo(2);
    if (b.shape == "mesh") {
      // Markers where the surface is (a mesh is not retracted: it has no centre to shrink to).
      const mesh::StlReadResult stl = mesh::read_stl(b.mesh);
      // In 2D the outline of the mesh in the middle of the box's thickness.
      const auto& tris = stl.mesh.triangles();
      const std::vector<std::array<int, 3>> all(tris.begin(), tris.end());
      ImmersedBody body =
          grid.dims() == 2
              ? section_body(b.name, stl.mesh.vertices(), all, 0.5 * (grid.lo(2) + grid.hi(2)),
                             b.centre, b.spacing * h, h, grid.hi(2) - grid.lo(2))
              : surface_body(b.name, stl.mesh.vertices(), all, b.centre, b.spacing * h, h);
      body.set_motion(b.motion);
      out.push_back(std::move(body));
      continue;
    }
    const double r = b.radius - b.retraction * h;
    if (!(r > 0.5 * h))
      throw InputError("[body." + b.name +
                       "]: the radius is less than a cell width; refine the "
                       "grid around the body");
    ImmersedBody body =
        b.shape == "sphere"
            ? sphere_body(b.name, b.centre, r, b.spacing * h, h)
            : cylinder_body(
                  b.name, b.centre, r, length,
                  grid.dims() == 2
                      ? 1
                      : std::max(1, static_cast<int>(std::lround(length / (b.spacing * h)))),
                  b.spacing * h, h);
    if (b.shape == "cylinder") body.centre.z = 0.5 * (grid.lo(2) + grid.hi(2));
    body.set_motion(b.motion);
    out.push_back(std::move(body));
  }
  return out;
}

FlowCase read_flow_case_collectively(const config::Config& cfg) {
  try {
    return read_flow_case(cfg);
  } catch (const CollectiveInputError&) {
    throw;
  } catch (const InputError& e) {
    throw CollectiveInputError(e.what());
  }
}

} // namespace pstac::cfd
