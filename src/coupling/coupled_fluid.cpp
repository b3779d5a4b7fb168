#include "coupling/coupled_fluid.hpp"

#include "cfd/flow_case.hpp"
#include "cfd/flow_output.hpp"
#include "cfd/petsc_session.hpp"
#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "coupling/coupled_layout.hpp"
#include "coupling/fluid_coupling.hpp"
#include "coupling/immersed_meshes.hpp"
#include "io/timeseries_csv.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <memory>

namespace pstac::coupling {

using config::Dim;
using config::key;
using config::real_key;
using config::Type;

void add_coupling_schema(config::Schema& s, bool required) {
  cfd::add_flow_schema(s);
  if (!required)
    for (const char* name : {"grid", "fluid", "boundary", "cfd"}) s.section(name).required = false;
  for (config::KeySpec& k : s.section("cfd").keys)
    if (k.name == "end_time") {
      k.required = false;
      k.default_value = "0";
      k.help = "Not used: [simulation] duration ends a coupled run.";
    }
  auto& c = s.section("coupling");
  c.help = "The particle-fluid exchange (src/coupling/fluid_coupling.hpp states the model).";
  c.keys = {
      config::choice("drag", {"di_felice", "gidaspow", "schiller_naumann"}, "di_felice",
                     "Drag law: di_felice (Di Felice 1994: a sphere among others, the local fluid "
                     "fraction), gidaspow (Ergun below a fluid fraction of 0.8, Wen & Yu above) "
                     "or schiller_naumann (a single sphere in clear fluid)."),
      key("two_way", Type::Bool, Dim::None, "on",
          "Whether the fluid feels the drag's reaction (off: the particles only feel the fluid)."),
      key("volume_averaged", Type::Bool, Dim::None, "on",
          "Whether the fluid's continuity and the reaction carry the fluid fraction (off: a "
          "clear fluid, the dilute limit; the drag law sees the fraction either way)."),
      key("dem_steps", Type::Integer, Dim::None, "0",
          "DEM steps per fluid step (0: from interval).", 0, 1e9),
      real_key("interval", Dim::Time, "0",
               "The fluid's time step, a whole number of DEM steps (0: dem_steps sets it).", 0.0,
               1e9),
      real_key("min_cell_diameters", Dim::None, "1.5",
               "Smallest fluid cell width allowed, in largest particle diameters: finer cells "
               "cannot hold a particle's volume (unresolved coupling needs cells larger than the "
               "particles).",
               1.0, 1e6),
      real_key("max_cell_diameters", Dim::None, "50",
               "Largest fluid cell width allowed, in smallest particle diameters: coarser cells "
               "smear a bed's fluid fraction and the flow around it beyond what the drag laws "
               "were fitted for.",
               1.0, 1e9),
      real_key("min_fluid_fraction", Dim::None, "0.2",
               "Floor of the fluid fraction the drag law sees.", 0.01, 1.0),
      key("immersed", Type::String, Dim::None, "",
          "Meshes the fluid sees (resolved coupling): names of the run's meshes ([mesh.NAME], "
          "the drilling scenario's bit), comma-separated. Each forces the fluid to its surface's "
          "velocity (direct forcing, [cfd] forcing_iterations) and feels the fluid's force and "
          "torque in its force-controlled motion."),
      real_key("marker_spacing", Dim::None, "1",
               "Distance between an immersed mesh's forcing points, in cell widths.", 0.2, 4.0),
      real_key("start_time", Dim::Time, "0",
               "When the fluid starts, from rest: before it the particles move without the fluid "
               "(a bed settles dry, then the flow starts through it).",
               0.0, 1e9),
  };
  s.section("output").keys.push_back(real_key(
      "field_interval", Dim::Time, "0",
      "Simulated time between fluid field snapshots (HDF5 + fluid.xdmf); 0: the last only.", 0.0,
      1e9));
}

namespace {

// Numbers in messages: six significant digits, no trailing zeros.
std::string num(double v) {
  return fmt::format("{:.6g}", v);
}

// DEM steps per fluid step from [coupling] dem_steps or interval.
long dem_steps_per_fluid_step(const config::Config& cfg, double dem_dt) {
  const long n = static_cast<long>(cfg.integer("coupling", "dem_steps"));
  const double interval = cfg.real("coupling", "interval");
  if ((n > 0) == (interval > 0.0))
    throw CollectiveInputError(cfg.where("coupling", "dem_steps") +
                               ": give exactly one of [coupling] dem_steps and interval");
  if (n > 0) return n;
  const double steps = interval / dem_dt;
  const long whole = std::lround(steps);
  if (whole < 1 || std::fabs(steps - whole) > 1e-6 * steps)
    throw CollectiveInputError(
        cfg.where("coupling", "interval") + ": " + num(interval) + " s is " + num(steps) +
        " DEM steps of " + num(dem_dt) +
        " s, not a whole number: use dem_steps, or set [simulation] timestep so that it divides");
  return whole;
}

// Largest and smallest particle diameters that exist or will be inserted (all ranks).
std::pair<double, double> diameter_range(const dem::Solver& solver) {
  double dmax = 0.0, dmin = 1e300;
  for (std::size_t i = 0; i < solver.owned_count(); ++i) {
    dmax = std::max(dmax, 2.0 * solver.particles.radius[i]);
    dmin = std::min(dmin, 2.0 * solver.particles.radius[i]);
  }
  for (const auto& ins : solver.inserters()) {
    dmax = std::max(dmax, ins.spec().sizes.max_diameter());
    dmin = std::min(dmin, ins.spec().sizes.min_diameter());
  }
  double v[2] = {dmax, -dmin};
  MPI_Allreduce(MPI_IN_PLACE, v, 2, MPI_DOUBLE, MPI_MAX, solver.comm());
  return {-v[1], v[0]};
}

void check_cell_size(const config::Config& cfg, const cfd::FluidGrid& grid,
                     const dem::Solver& solver) {
  const auto [dmin, dmax] = diameter_range(solver);
  if (dmax <= 0.0) return;
  double hmin = 1e300, hmax = 0.0;
  for (int a = 0; a < 3; ++a) {
    hmin = std::min(hmin, grid.min_width(a));
    hmax = std::max(hmax, (grid.hi(a) - grid.lo(a)) / grid.cells(a));
  }
  const double lo = cfg.real("coupling", "min_cell_diameters");
  const double hi = cfg.real("coupling", "max_cell_diameters");
  if (hmin < lo * dmax)
    throw CollectiveInputError(
        cfg.where("coupling", "min_cell_diameters") + ": the fluid cells (" + num(hmin) +
        " m) are finer than " + num(lo) + " times the largest particle diameter (" + num(dmax) +
        " m): unresolved coupling needs cells larger than the particles; coarsen [grid]");
  if (hmax > hi * dmin)
    throw CollectiveInputError(cfg.where("coupling", "max_cell_diameters") + ": the fluid cells (" +
                               num(hmax) + " m) are coarser " + "than " + num(hi) +
                               " times the smallest particle diameter (" + num(dmin) +
                               " m); refine [grid]");
}

CouplingSettings read_settings(const config::Config& cfg, const cfd::FlowCase& fc) {
  CouplingSettings s;
  const std::string& law = cfg.string("coupling", "drag");
  s.drag = law == "schiller_naumann" ? DragLaw::SchillerNaumann
           : law == "gidaspow"       ? DragLaw::Gidaspow
                                     : DragLaw::DiFelice;
  s.density = fc.density;
  s.viscosity = fc.settings.momentum.nu * fc.density;
  s.two_way = cfg.boolean("coupling", "two_way");
  s.volume_averaged = cfg.boolean("coupling", "volume_averaged");
  s.min_fluid_fraction = cfg.real("coupling", "min_fluid_fraction");
  return s;
}

// The [coupling] key that set the fluid step (for messages).
const char* step_key(const config::Config& cfg) {
  return cfg.integer("coupling", "dem_steps") > 0 ? "dem_steps" : "interval";
}

// Phase "check": what a coupled run cannot take, before anything is built or written; the
// fluid falls with the particles' gravity. Returns the DEM steps per fluid step.
long check_inputs(const config::Config& cfg, cfd::FlowCase& fc, scenarios::DemSetup& setup) {
  const dem::Solver& solver = *setup.solver;
  if (setup.backend == "cuda")
    throw CollectiveInputError(cfg.where("simulation", "backend") +
                               ": coupled runs step the particles on the CPU (the fluid's "
                               "forces are not on the GPU backend yet)");
  setup.backend = "cpu";
  if (!cfg.string("restart", "from").empty())
    throw CollectiveInputError(cfg.where("restart", "from") +
                               ": coupled runs do not restart yet (the fluid's state is not in "
                               "the checkpoint)");
  if (fc.fixed_dt > 0.0)
    throw CollectiveInputError(cfg.where("cfd", "dt") +
                               ": a coupled run's fluid step is [coupling] dem_steps or interval");
  const Vec3 g = solver.settings().gravity;
  if (cfg.user_set("fluid", "gravity") && norm(fc.settings.momentum.acceleration - g) > 1e-12)
    throw CollectiveInputError(cfg.where("fluid", "gravity") +
                               ": in a coupled run the fluid falls with [simulation] gravity");
  fc.settings.momentum.acceleration = g; // the hydrostatic pressure buoys the particles
  if (fc.dims != 3)
    throw CollectiveInputError(cfg.where("grid", "dims") + ": coupled runs need a 3D grid");
  if (!fc.bodies.empty())
    throw CollectiveInputError(
        cfg.where("body." + fc.bodies.front().name, "shape") +
        ": a coupled run's fluid sees its meshes, not [body.*] sections (the particles would "
        "pass through them): make it a [mesh.NAME] and name it in [coupling] immersed");
  const double start = cfg.real("coupling", "start_time");
  const double duration = cfg.real("simulation", "duration");
  if (start >= duration && start > 0.0)
    throw CollectiveInputError(cfg.where("coupling", "start_time") + ": the fluid would start at " +
                               num(start) + " s, not before the run ends ([simulation] duration " +
                               num(duration) + " s)");
  return dem_steps_per_fluid_step(cfg, solver.settings().dt);
}

// coupling.csv (rank 0) and the fluid field snapshots.
class CouplingRecord {
public:
  CouplingRecord(const cfd::FlowCase& fc, const cfd::FlowSolver& flow,
                 const FluidCoupling& coupling, const ImmersedMeshes& immersed,
                 const io::RunDirectory& dir)
      : density_(fc.density), fields_{flow, dir, fc.density,
                                      {},   {},  {{"solid_fraction", &coupling.solid_fraction()}}},
        field_every_(fc.field_interval),
        next_field_(fc.field_interval > 0 ? fc.field_interval : 1e300) {
    std::vector<io::Column> columns{{"time", "s"},
                                    {"drag_x", "N"},
                                    {"drag_y", "N"},
                                    {"drag_z", "N"},
                                    {"pressure_force_z", "N"},
                                    {"particle_velocity_x", "m/s"},
                                    {"particle_velocity_y", "m/s"},
                                    {"particle_velocity_z", "m/s"},
                                    {"max_solid_fraction", ""},
                                    {"max_drag_rate", "1/s"},
                                    {"fluid_kinetic_energy", "m^5/s^2"},
                                    {"pressure_iterations", ""}};
    // Probe points [point.NAME]: their pressure (Pa) in every row.
    for (const cfd::ProbePoint& q : fc.points) {
      probes_.push_back(q.at);
      columns.push_back({"p_" + q.name, "Pa"});
    }
    // Immersed meshes: the fluid's force and torque (about the mesh's torque point) on each.
    for (const mesh::MeshBody* m : immersed.meshes()) {
      for (const char* c : {"x", "y", "z"})
        columns.push_back({m->name() + "_fluid_force_" + c, "N"});
      for (const char* c : {"x", "y", "z"})
        columns.push_back({m->name() + "_fluid_torque_" + c, "N m"});
      // and its motion: the velocity of its torque point and its angular velocity.
      for (const char* c : {"x", "y", "z"})
        columns.push_back({m->name() + "_velocity_" + c, "m/s"});
      for (const char* c : {"x", "y", "z"}) columns.push_back({m->name() + "_omega_" + c, "rad/s"});
    }
    immersed_ = &immersed;
    if (dir.is_root())
      series_ = std::make_unique<io::TimeSeriesWriter>(dir.root() / "coupling.csv", columns);
  }

  // One row after a fluid step, and the fields when due (collective).
  void after_fluid_step(const dem::Solver& solver, const cfd::FlowSolver& flow,
                        const FluidCoupling& coupling, int iterations) {
    const Vec3 vp = mean_particle_velocity(solver);
    const double ke = flow.kinetic_energy();
    const auto at_probes = cfd::sample_points(flow, probes_);
    if (series_) {
      const Vec3 d = coupling.drag_force();
      std::vector<double> row{solver.time,
                              d.x,
                              d.y,
                              d.z,
                              coupling.pressure_force().z,
                              vp.x,
                              vp.y,
                              vp.z,
                              coupling.max_solid_fraction(),
                              coupling.max_drag_rate(),
                              ke,
                              static_cast<double>(iterations)};
      for (const auto& v : at_probes) row.push_back(density_ * v[3]);
      for (std::size_t k = 0; k < immersed_->meshes().size(); ++k) {
        const cfd::BodyLoad& l = flow.body_loads()[k];
        const mesh::MeshBody& m = *immersed_->meshes()[k];
        const Vec3 v = m.motion().velocity().at(m.torque_point());
        for (const Vec3& w :
             {l.force * density_, l.torque * density_, v, m.motion().velocity().omega})
          for (const double c : {w.x, w.y, w.z}) row.push_back(c);
      }
      series_->append(row);
    }
    if (flow.time() >= next_field_ * (1.0 - 1e-12)) {
      fields_.write();
      while (next_field_ <= flow.time() * (1.0 + 1e-12)) next_field_ += field_every_;
    }
  }

  // The last fields (unless just written) and the series closed (collective).
  void close(const cfd::FlowSolver& flow) {
    if (fields_.times.empty() || fields_.times.back() != flow.time()) fields_.write();
    if (series_) series_->close();
  }

private:
  double density_;
  cfd::FieldSeries fields_;
  double field_every_, next_field_;
  std::vector<Vec3> probes_;
  const ImmersedMeshes* immersed_ = nullptr;
  std::unique_ptr<io::TimeSeriesWriter> series_;
};

// Phase "fluid step": one fluid step from the particles' fields at its start, checked.
struct FluidStepper {
  const config::Config& cfg;
  const cfd::FlowCase& fc;
  dem::Solver& solver;
  cfd::FlowSolver& flow;
  FluidCoupling& coupling;
  ImmersedMeshes& immersed;
  CouplingRecord& record;
  double dt;
  long steps = 0, iterations = 0;

  void operator()() {
    coupling.update_fields(solver.particles, solver.owned_indices());
    immersed.before_fluid_step(flow);
    const double lim = flow.stable_dt() / fc.settings.safety;
    if (dt > lim)
      throw RunError("coupled: at t = " + num(flow.time()) + " s the fluid step " + num(dt) +
                     " s exceeds the fluid's stable limit " + num(lim) + " s: lower [coupling] " +
                     step_key(cfg));
    if (coupling.settings().two_way && coupling.max_drag_rate() * dt > 1.0)
      throw RunError("coupled: at t = " + num(flow.time()) + " s the fluid step " + num(dt) +
                     " s is longer than the drag relaxation time " +
                     num(1.0 / coupling.max_drag_rate()) +
                     " s of the densest cell (the explicit reaction would oscillate): lower "
                     "[coupling] " +
                     step_key(cfg));
    const cfd::StepStats st = flow.step(dt);
    if (!st.solve.converged)
      throw RunError("coupled: the pressure solve did not converge at fluid step " +
                     num(flow.steps()) + " (" + st.solve.reason + ")");
    if (!std::isfinite(st.change))
      throw RunError("coupled: the fluid velocity is no longer finite at t = " + num(flow.time()) +
                     " s");
    coupling.after_fluid_step();
    immersed.after_fluid_step(flow, fc.density);
    ++steps;
    iterations += st.solve.iterations;
    coupling.reduce(solver.comm());
    record.after_fluid_step(solver, flow, coupling, st.solve.iterations);
  }
};

void summarise(io::Summary& summary, const config::Config& cfg, const dem::Solver& solver,
               const cfd::FluidLayout& layout, const FluidCoupling& coupling,
               const ImmersedMeshes& immersed, const FluidStepper& fluid, long per_fluid) {
  summary.set("coupling.fluid_steps", fluid.steps);
  summary.set("coupling.dem_steps_per_fluid_step", per_fluid);
  summary.set("coupling.fluid_dt_s", fluid.dt);
  summary.set("coupling.start_time_s", cfg.real("coupling", "start_time"));
  summary.set("coupling.drag_law", cfg.string("coupling", "drag"));
  summary.set("coupling.two_way", coupling.settings().two_way);
  summary.set("coupling.pressure_iterations_mean",
              fluid.steps > 0 ? static_cast<double>(fluid.iterations) / fluid.steps : 0.0);
  summary.set("coupling.fluid_cells", layout.grid().total_cells());
  summary.set("coupling.patches", layout.patch_count());
  const Vec3 vp = mean_particle_velocity(solver);
  summary.set("coupling.final_particle_velocity_m_s", std::vector<double>{vp.x, vp.y, vp.z});
  summary.set("coupling.max_solid_fraction", coupling.max_solid_fraction());
  for (std::size_t k = 0; k < immersed.meshes().size(); ++k) {
    const mesh::MeshBody& m = *immersed.meshes()[k];
    const std::string pre = "coupling.immersed." + m.name() + ".";
    const Vec3 f = m.external_load().force, t = m.external_load().torque;
    summary.set(pre + "markers", static_cast<long>(immersed.markers()[k]));
    summary.set(pre + "final_fluid_force_N", std::vector<double>{f.x, f.y, f.z});
    summary.set(pre + "final_fluid_torque_N_m", std::vector<double>{t.x, t.y, t.z});
    const auto& rv = m.motion().velocity();
    summary.set(pre + "final_velocity_m_s",
                std::vector<double>{rv.linear.x, rv.linear.y, rv.linear.z});
    summary.set(pre + "final_angular_velocity_rad_s",
                std::vector<double>{rv.omega.x, rv.omega.y, rv.omega.z});
  }
}

} // namespace

Vec3 mean_particle_velocity(const dem::Solver& solver) {
  double v[4] = {0, 0, 0, 0};
  for (std::size_t i = 0; i < solver.owned_count(); ++i) {
    v[0] += solver.particles.v[i].x;
    v[1] += solver.particles.v[i].y;
    v[2] += solver.particles.v[i].z;
    v[3] += 1.0;
  }
  MPI_Allreduce(MPI_IN_PLACE, v, 4, MPI_DOUBLE, MPI_SUM, solver.comm());
  return v[3] > 0 ? Vec3{v[0] / v[3], v[1] / v[3], v[2] / v[3]} : Vec3{};
}

struct CoupledFluid::State {
  const config::Config& cfg;
  const scenarios::RunContext& ctx;
  dem::Solver& solver;
  cfd::FlowCase fc;
  long per_fluid = 0;
  double start = 0.0;
  std::unique_ptr<cfd::FluidGrid> grid;
  std::unique_ptr<cfd::FluidLayout> layout;
  std::unique_ptr<cfd::FlowSolver> flow;
  FluidCoupling* coupling = nullptr; // owned by the solver (a force contributor)
  std::unique_ptr<ImmersedMeshes> immersed;
  std::unique_ptr<CouplingRecord> record;
  std::unique_ptr<FluidStepper> fluid;
  long since = 0;

  State(const config::Config& c, const scenarios::RunContext& x, scenarios::DemSetup& setup)
      : cfg(c), ctx(x), solver(*setup.solver), fc(cfd::read_flow_case_collectively(c)) {}
};

CoupledFluid::CoupledFluid(const config::Config& cfg, const scenarios::RunContext& ctx,
                           scenarios::DemSetup& setup)
    : s_(std::make_unique<State>(cfg, ctx, setup)) {
  State& s = *s_;
  cfd::ensure_petsc(ctx.command_line);
  s.per_fluid = check_inputs(cfg, s.fc, setup);
  s.start = cfg.real("coupling", "start_time");
  const double fluid_dt = s.per_fluid * s.solver.settings().dt;
  s.grid = std::make_unique<cfd::FluidGrid>(s.fc.axes, s.fc.dims, s.fc.periodic, 2,
                                            cfg.source_file() + ": [grid]");
  s.solver.insert_due();
  check_cell_size(cfg, *s.grid, s.solver);
  const cfd::PatchPlan plan = shared_patches(*s.grid, s.solver, cfg);
  s.layout = std::make_unique<cfd::FluidLayout>(*s.grid, plan.cuts, plan.owner, ctx.comm);
  s.flow = std::make_unique<cfd::FlowSolver>(*s.layout, s.fc.bc, s.fc.settings);
  const double limit = s.flow->stable_dt() / s.fc.settings.safety;
  if (fluid_dt > limit)
    throw CollectiveInputError(cfg.where("coupling", step_key(cfg)) + ": the fluid step " +
                               num(fluid_dt) + " s is above the fluid's stable limit " +
                               num(limit) +
                               " s (viscous limit at rest); take fewer DEM steps per fluid step");
  s.immersed = std::make_unique<ImmersedMeshes>(cfg, s.solver, *s.flow);
  auto owned = std::make_unique<FluidCoupling>(*s.flow, read_settings(cfg, s.fc));
  s.coupling = owned.get();
  s.solver.add_contributor(std::move(owned));
  // Inactive until the fluid starts (start_fluid), at once or at start_time.
  s.coupling->set_active(false);
}

CoupledFluid::~CoupledFluid() = default;

namespace {
// The fluid starts: its clock at the run's, the particles feel it, its first step.
void start_fluid(dem::Solver& solver, cfd::FlowSolver& flow, FluidCoupling& coupling,
                 FluidStepper& fluid) {
  flow.start_clock_at(solver.time);
  coupling.set_active(true);
  fluid();
}
} // namespace

void CoupledFluid::open(const io::RunDirectory& dir) {
  State& s = *s_;
  if (dir.is_root() && !s.ctx.quiet && !s.ctx.nested)
    std::printf("pstac: coupled: fluid %d x %d x %d cells in %d patches (the particles' blocks), "
                "one fluid step per %ld DEM steps (%.4g s), drag %s, %s\n",
                s.grid->cells(0), s.grid->cells(1), s.grid->cells(2), s.layout->patch_count(),
                s.per_fluid, s.per_fluid * s.solver.settings().dt,
                s.cfg.string("coupling", "drag").c_str(),
                s.coupling->settings().two_way ? "two-way" : "one-way (no reaction on the fluid)");
  if (dir.is_root() && !s.ctx.quiet && !s.ctx.nested) {
    for (std::size_t k = 0; k < s.immersed->meshes().size(); ++k)
      std::printf("pstac: coupled: mesh %s in the fluid: %zu forcing points\n",
                  s.immersed->meshes()[k]->name().c_str(), s.immersed->markers()[k]);
    if (!s.immersed->empty() && s.flow->body_width_variation() > 0.05)
      std::printf("pstac: warning: cell widths change by %.0f %% within two cells of an immersed "
                  "mesh; the delta kernel assumes a uniform grid there\n",
                  100.0 * s.flow->body_width_variation());
  }
  s.record = std::make_unique<CouplingRecord>(s.fc, *s.flow, *s.coupling, *s.immersed, dir);
  s.fluid = std::make_unique<FluidStepper>(FluidStepper{s.cfg, s.fc, s.solver, *s.flow, *s.coupling,
                                                        *s.immersed, *s.record,
                                                        s.per_fluid * s.solver.settings().dt});
  // The fluid leads: each fluid step, from the particles' fields of its start, is taken before
  // the DEM steps it spans (the first before the first DEM step after start_time, so that the
  // particles start in the hydrostatic pressure); the drag's reaction of those steps enters the
  // next one. Before start_time the particles move alone.
  if (s.start <= 0.0) start_fluid(s.solver, *s.flow, *s.coupling, *s.fluid);
}

void CoupledFluid::after_dem_step() {
  State& s = *s_;
  if (!s.coupling->active()) {
    if (s.solver.time >= s.start * (1.0 - 1e-12))
      start_fluid(s.solver, *s.flow, *s.coupling, *s.fluid);
    return;
  }
  if (++s.since < s.per_fluid) return;
  s.since = 0;
  (*s.fluid)();
}

void CoupledFluid::close(io::Summary& summary) {
  State& s = *s_;
  s.record->close(*s.flow);
  summarise(summary, s.cfg, s.solver, *s.layout, *s.coupling, *s.immersed, *s.fluid, s.per_fluid);
}

long CoupledFluid::fluid_steps() const {
  return s_->fluid ? s_->fluid->steps : 0;
}

} // namespace pstac::coupling
