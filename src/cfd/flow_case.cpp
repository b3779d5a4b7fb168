#include "cfd/flow_case.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"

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

double comp(const Vec3& v, int a) {
  return a == 0 ? v.x : (a == 1 ? v.y : v.z);
}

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
      key("patch_cells", Type::Integer, Dim::None, "8",
          "Cells per patch (the blocks the ranks own) along each axis, at least.", 2, 1e6),
  };
  for (int a = 0; a < 3; ++a) {
    const std::string x = kAxis[a];
    grid.keys.push_back(key("cells_" + x, Type::Integer, Dim::None, a == 2 ? "1" : "32",
                            "Cells along " + x + (a == 2 ? " (ignored in 2D)." : "."), 1, 1e8));
    grid.keys.push_back(choice("grading_" + x, {"uniform", "geometric", "tanh"}, "uniform",
                               "Cell sizes along " + x +
                                   ": uniform, geometric (each cell stretch_" + x +
                                   " times the one before) or tanh stretching."));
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
  };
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
      throw InputError(cfg.where("boundary", std::string(kAxis[a]) + (p0 ? "_hi" : "_lo")) +
                       ": periodic needs both sides of the axis periodic");
    fc.periodic[a] = p0;
  }
  fc.density = cfg.real("fluid", "density");
  if (!(fc.density > 0.0)) throw InputError(cfg.where("fluid", "density") + ": must be > 0");
  const double mu = cfg.real("fluid", "viscosity");
  if (!(mu > 0.0)) throw InputError(cfg.where("fluid", "viscosity") + ": must be > 0");
  fc.settings.momentum.nu = mu / fc.density;
  fc.settings.momentum.acceleration = cfg.vec3("fluid", "gravity");
  fc.settings.momentum.upwind = cfg.real("cfd", "upwind");
  fc.settings.safety = cfg.real("cfd", "safety");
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
  return fc;
}

} // namespace pstac::cfd
