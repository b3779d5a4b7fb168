// Scenario "cfd": a fluid-only run of the projection solver (cavity, channel, bearing...).
#include "cfd/flow_case.hpp"
#include "cfd/flow_record.hpp"
#include "cfd/petsc_session.hpp"
#include "cfd/registration.hpp"
#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "core/progress.hpp"
#include "io/atomic_file.hpp"
#include "io/provenance.hpp"
#include "io/run_directory.hpp"
#include "io/summary_json.hpp"
#include "io/timeseries_csv.hpp"
#include "scenarios/registry.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

namespace pstac::cfd {

namespace {

using config::Dim;
using config::key;
using config::real_key;
using config::Type;

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "cfd";
  s.help = "Incompressible Navier-Stokes on a staggered graded grid (Chorin projection, PETSc "
           "pressure solve): cavity, channel and bearing flows.";
  add_flow_schema(s);
  auto& out = s.section("output");
  out.help = "Run directory, field snapshots and progress lines.";
  out.keys = {
      key("dir", Type::String, Dim::None, "results/cfd", "Run directory."),
      real_key("field_interval", Dim::Time, "0",
               "Simulated time between field snapshots (HDF5 + fluid.xdmf); 0: the last only.",
               0.0),
      real_key("progress_interval", Dim::Time, "5s", "Wall-clock time between progress lines.",
               0.0),
  };
  return s;
}

const config::Schema& cfd_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

// How a run went: for the summary and the closing line.
struct RunTally {
  long total_its = 0;
  int max_its = 0;
  StepStats last;
  double dt_first = 0.0, dt_last = 0.0;
  std::string stop = "end_time";
  double wall = 0.0;
};

void write_run_records(const config::Config& cfg, const scenarios::RunContext& ctx,
                       const io::RunDirectory& dir) {
  io::write_text_atomic(dir.config_ini(), cfg.effective_ini());
  io::ProvenanceInput prov;
  prov.backend = "cpu";
  prov.command_line = ctx.command_line;
  io::write_json_atomic(dir.provenance_json(), io::make_provenance(prov, ctx.comm));
}

// The time loop: steps until end_time, a steady state or max_steps; rows every 10 steps.
RunTally run_steps(const FlowCase& fc, FlowSolver& flow, FlowRecord& record, FieldSeries& fields,
                   bool talk) {
  RunTally t;
  Progress progress(talk, fc.end_time, fc.progress_interval);
  double next_field = fc.field_interval > 0.0 ? fc.field_interval : fc.end_time * 2.0 + 1.0;
  while (flow.time() < fc.end_time * (1.0 - 1e-12)) {
    double dt = fc.fixed_dt > 0.0 ? fc.fixed_dt : flow.stable_dt();
    dt = std::min(dt, fc.end_time - flow.time());
    if (flow.steps() == 0) {
      t.dt_first = dt;
      if (talk)
        std::printf("pstac: time step %.4g s (%s)\n", dt,
                    fc.fixed_dt > 0 ? "fixed" : "stable limit x safety, per step");
    }
    t.last = flow.step(dt);
    t.dt_last = dt;
    if (!t.last.solve.converged)
      throw RunError("cfd: the pressure solve did not converge at step " +
                     std::to_string(flow.steps()) + " (" + t.last.solve.reason +
                     "); try [cfd] petsc_options or a smaller safety");
    if (!std::isfinite(t.last.change))
      throw RunError("cfd: the velocity is no longer finite at step " +
                     std::to_string(flow.steps()) + "; reduce [cfd] safety or dt");
    t.total_its += t.last.solve.iterations;
    t.max_its = std::max(t.max_its, t.last.solve.iterations);
    if (flow.steps() % 10 == 0) record.append(t.last, dt);
    if (flow.time() >= next_field * (1.0 - 1e-12)) {
      fields.write();
      next_field += fc.field_interval;
    }
    if (progress.due()) {
      char extra[128];
      std::snprintf(extra, sizeof extra, "|du|/dt %.3g, %d pressure its", t.last.change / dt,
                    t.last.solve.iterations);
      progress.update(flow.steps(), flow.time(), extra);
    }
    if (fc.steady_tolerance > 0.0 && t.last.change / dt < fc.steady_tolerance) {
      t.stop = "steady";
      break;
    }
    if (fc.max_steps > 0 && flow.steps() >= fc.max_steps) {
      t.stop = "max_steps";
      break;
    }
  }
  progress.finish(flow.steps(), flow.time());
  return t;
}

void write_summary(const FlowSolver& flow, const FlowRecord& record, const RunTally& t,
                   const io::RunDirectory& dir) {
  const FluidLayout& layout = flow.layout();
  const FluidGrid& grid = layout.grid();
  int nranks = 1;
  MPI_Comm_size(layout.comm(), &nranks);
  const double steps = static_cast<double>(flow.steps());
  io::Summary s;
  s.set("cfd.dims", grid.dims());
  s.set("cfd.cells", grid.total_cells());
  s.set("cfd.patches", layout.patch_count());
  s.set("cfd.ranks", nranks);
  s.set("cfd.steps", flow.steps());
  s.set("cfd.ab2_steps", flow.ab2_steps());
  s.set("cfd.min_cell_width_m",
        std::vector<double>{grid.min_width(0), grid.min_width(1), grid.min_width(2)});
  s.set("cfd.time_s", flow.time());
  s.set("cfd.first_dt_s", t.dt_first);
  s.set("cfd.stopped_by", t.stop);
  s.set("cfd.pressure_solver", flow.solver_method());
  s.set("cfd.pressure_iterations_mean", steps > 0 ? t.total_its / steps : 0.0);
  s.set("cfd.pressure_iterations_max", t.max_its);
  s.set("cfd.final_change_rate_m_s2", t.last.change / std::max(t.dt_last, 1e-300));
  s.set("cfd.final_divergence_m_s", t.last.divergence);
  s.set("cfd.wall_time_s", t.wall);
  s.set("cfd.seconds_per_cell_step", t.wall / std::max(1.0, steps * grid.total_cells()));
  for (const auto& [name, value] : record.last_observations()) s.set("cfd.last." + name, value);
  s.write(dir.summary_json());
}

int cfd_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  const FlowCase fc = read_flow_case_collectively(cfg);
  ensure_petsc(ctx.command_line);
  int nranks = 1;
  MPI_Comm_size(ctx.comm, &nranks);
  const FluidGrid grid(fc.axes, fc.dims, fc.periodic, 2, cfg.source_file() + ": [grid]");
  long patches = 1;
  for (int a = 0; a < grid.dims(); ++a) patches *= std::max(1, grid.cells(a) / fc.patch_cells);
  if (patches < nranks)
    throw CollectiveInputError(
        cfg.where("grid", "patch_cells") + ": the grid makes " + std::to_string(patches) +
        " patches of at least " + std::to_string(fc.patch_cells) + " cells for " +
        std::to_string(nranks) + " ranks; lower patch_cells, refine the grid or use fewer ranks");
  const PatchPlan plan = standalone_patches(grid, nranks, fc.patch_cells);
  const FluidLayout layout(grid, plan.cuts, plan.owner, ctx.comm);
  io::RunDirectory dir(cfg.string("output", "dir"), ctx.comm);
  const bool talk = dir.is_root() && !ctx.quiet && !ctx.nested;
  const auto wall0 = std::chrono::steady_clock::now();
  // The only input error the solver's set-up raises is PETSc's rejection of its options.
  const std::unique_ptr<FlowSolver> solver = [&] {
    try {
      return std::make_unique<FlowSolver>(layout, fc.bc, fc.settings);
    } catch (const CollectiveInputError& e) {
      throw CollectiveInputError(cfg.where("cfd", "petsc_options") + ": " + e.what());
    }
  }();
  FlowSolver& flow = *solver;
  flow.set_bodies(make_bodies(fc, grid));
  if (!fc.bodies.empty() && flow.body_width_variation() > 0.05 && talk)
    std::printf("pstac: warning: cell widths change by %.0f %% within two cells of an immersed "
                "body; the delta kernel assumes a uniform grid there\n",
                100.0 * flow.body_width_variation());
  if (talk)
    for (const ImmersedBody& b : flow.bodies())
      std::printf("pstac: immersed body %s: %zu markers\n", b.name.c_str(), b.markers());
  if (fc.fixed_dt > 0.0 && fc.fixed_dt > flow.stable_dt() / fc.settings.safety)
    throw CollectiveInputError(cfg.where("cfd", "dt") + ": " + std::to_string(fc.fixed_dt) +
                               " s is above the explicit scheme's stable limit " +
                               std::to_string(flow.stable_dt() / fc.settings.safety) +
                               " s at the start (advective CFL number or viscous limit); use "
                               "dt = 0 for the stable step");
  if (dir.is_root()) write_run_records(cfg, ctx, dir);
  if (talk)
    std::printf("pstac: cfd %dD, %d x %d x %d cells in %d patches on %d ranks; pressure solve %s; "
                "nu = %.4g m^2/s\n",
                grid.dims(), grid.cells(0), grid.cells(1), grid.cells(2), layout.patch_count(),
                nranks, flow.solver_method().c_str(), fc.settings.momentum.nu);
  FlowRecord record(fc, flow, dir);
  FieldSeries fields{flow, dir, fc.density, {}, {}, {}};
  RunTally t = run_steps(fc, flow, record, fields, talk);
  if (fields.times.empty() || fields.times.back() != flow.time()) fields.write();
  for (const ProbeLine& line : fc.lines)
    write_probe_line(flow, line, fc.density, dir.root() / ("line_" + line.name + ".csv"));
  t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  record.close();
  if (!dir.is_root()) return 0;
  write_summary(flow, record, t, dir);
  if (!ctx.nested) {
    std::printf("pstac: cfd %ld steps to t = %.4g s (%s), %.1f pressure iterations per step "
                "(max %d), max |div u| %.2g m/s, %.1f s wall\n",
                flow.steps(), flow.time(), t.stop.c_str(),
                flow.steps() ? static_cast<double>(t.total_its) / flow.steps() : 0.0, t.max_its,
                t.last.divergence, t.wall);
    std::printf("pstac: results in %s\n", dir.root().c_str());
  }
  return 0;
}

} // namespace

void register_cfd() {
  scenarios::add_scenario({"cfd",
                           "incompressible flow on a staggered graded grid: cavity, channel, "
                           "bearing (Chorin projection, PETSc)",
                           &cfd_schema, &cfd_run});
}

} // namespace pstac::cfd
