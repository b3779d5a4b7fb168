// Scenario "cfd": a fluid-only run of the projection solver (cavity, channel, bearing...).
#include "cfd/flow_case.hpp"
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

struct FieldWriter {
  const FlowSolver& flow;
  const io::RunDirectory& dir;
  double density;
  std::vector<std::string> names;
  std::vector<double> times;
  void write() {
    char name[64];
    std::snprintf(name, sizeof name, "fluid_%06zu.h5", names.size());
    write_fields_h5(flow, density, dir.snapshots_dir() / name);
    names.push_back(std::string("snapshots/") + name);
    times.push_back(flow.time());
    if (dir.is_root())
      io::write_text_atomic(dir.root() / "fluid.xdmf",
                            fields_xdmf(flow.layout().grid(), names, times));
  }
};

int cfd_run(const config::Config& cfg, const scenarios::RunContext& ctx) {
  // Every rank reads the same config, so every rank throws the same error: printed once.
  const FlowCase fc = [&] {
    try {
      return read_flow_case(cfg);
    } catch (const CollectiveInputError&) {
      throw;
    } catch (const InputError& e) {
      throw CollectiveInputError(e.what());
    }
  }();
  ensure_petsc(ctx.command_line);
  int nranks = 1;
  MPI_Comm_size(ctx.comm, &nranks);
  const FluidGrid grid(fc.axes, fc.dims, fc.periodic, 2, cfg.source_file() + ": [grid]");
  const PatchPlan plan = standalone_patches(grid, nranks, fc.patch_cells);
  const FluidLayout layout(grid, plan.cuts, plan.owner, ctx.comm);
  io::RunDirectory dir(cfg.string("output", "dir"), ctx.comm);
  const bool root = dir.is_root();
  const bool talk = root && !ctx.quiet && !ctx.nested;
  const auto wall0 = std::chrono::steady_clock::now();
  FlowSolver flow(layout, fc.bc, fc.settings);
  flow.set_bodies(make_bodies(fc, grid));
  if (!fc.bodies.empty()) {
    const double var = flow.body_width_variation();
    if (talk && var > 0.05)
      std::printf("pstac: warning: cell widths change by %.0f %% within two cells of an immersed "
                  "body; the delta kernel assumes a uniform grid there\n",
                  100.0 * var);
  }
  if (root) {
    io::write_text_atomic(dir.config_ini(), cfg.effective_ini());
    io::ProvenanceInput prov;
    prov.backend = "cpu";
    prov.command_line = ctx.command_line;
    io::write_json_atomic(dir.provenance_json(), io::make_provenance(prov, ctx.comm));
  }
  if (talk)
    std::printf("pstac: cfd %dD, %d x %d x %d cells in %d patches on %d ranks; pressure solve %s; "
                "nu = %.4g m^2/s\n",
                grid.dims(), grid.cells(0), grid.cells(1), grid.cells(2), layout.patch_count(),
                nranks, flow.solver_method().c_str(), fc.settings.momentum.nu);
  std::vector<io::Column> columns{{"step", ""},
                                  {"time", "s"},
                                  {"dt", "s"},
                                  {"pressure_iterations", ""},
                                  {"pressure_residual", ""},
                                  {"max_change_rate", "m/s2"},
                                  {"max_divergence", "m/s"},
                                  {"kinetic_energy", "J"}};
  const bool coefficients = fc.reference_speed > 0.0 && fc.reference_length > 0.0;
  for (const BodySpec& b : fc.bodies) {
    for (const char* q : {"fx", "fy", "fz"}) columns.push_back({b.name + "_" + q, "N"});
    columns.push_back({b.name + "_torque_z", "N m"});
    if (coefficients) {
      columns.push_back({b.name + "_cd", ""});
      columns.push_back({b.name + "_cl", ""});
    }
  }
  for (const ProbePoint& p : fc.points) {
    columns.push_back({p.name + "_p", "Pa"});
    for (const char* q : {"u", "v", "w"}) columns.push_back({p.name + "_" + q, "m/s"});
  }
  // Force coefficients c = 2 F / (rho U^2 A), A = D L_z in 2D (per unit length) or the
  // frontal area pi D^2 / 4 of a sphere in 3D.
  const double area =
      grid.dims() == 2 ? fc.reference_length * (grid.hi(2) - grid.lo(2))
                       : 0.25 * 3.14159265358979323846 * fc.reference_length * fc.reference_length;
  const double coef_scale =
      coefficients ? 2.0 / (fc.density * fc.reference_speed * fc.reference_speed * area) : 0.0;
  std::vector<Vec3> point_xyz;
  for (const ProbePoint& p : fc.points) point_xyz.push_back(p.at);
  auto observe = [&](std::vector<double>& row) {
    for (const BodyLoad& l : flow.body_loads()) {
      const Vec3 f = l.force * fc.density;
      row.insert(row.end(), {f.x, f.y, f.z, l.torque.z * fc.density});
      if (coefficients) row.insert(row.end(), {coef_scale * f.x, coef_scale * f.y});
    }
    const auto pv = sample_points(flow, point_xyz);
    for (const auto& v : pv) row.insert(row.end(), {fc.density * v[3], v[0], v[1], v[2]});
  };
  std::unique_ptr<io::TimeSeriesWriter> ts;
  if (root) ts = std::make_unique<io::TimeSeriesWriter>(dir.timeseries_csv(), columns);
  std::vector<double> last_row;
  FieldWriter fields{flow, dir, fc.density, {}, {}};
  Progress progress(talk, fc.end_time, fc.progress_interval);
  double next_field = fc.field_interval > 0.0 ? fc.field_interval : fc.end_time * 2.0 + 1.0;
  long total_its = 0;
  int max_its = 0;
  StepStats last;
  std::string stop = "end_time";
  double dt_first = 0.0;
  while (flow.time() < fc.end_time * (1.0 - 1e-12)) {
    double dt = fc.fixed_dt > 0.0 ? fc.fixed_dt : flow.stable_dt();
    dt = std::min(dt, fc.end_time - flow.time());
    if (flow.steps() == 0) {
      dt_first = dt;
      if (talk)
        std::printf("pstac: time step %.4g s (%s)\n", dt,
                    fc.fixed_dt > 0 ? "fixed" : "stable limit x safety, per step");
    }
    last = flow.step(dt);
    if (!last.solve.converged)
      throw RunError("cfd: the pressure solve did not converge at step " +
                     std::to_string(flow.steps()) + " (" + last.solve.reason +
                     "); try [cfd] petsc_options or a smaller safety");
    if (!std::isfinite(last.change))
      throw RunError("cfd: the velocity is no longer finite at step " +
                     std::to_string(flow.steps()) + "; reduce [cfd] safety or dt");
    total_its += last.solve.iterations;
    max_its = std::max(max_its, last.solve.iterations);
    const bool log_row = flow.steps() % 10 == 0;
    if (log_row) {
      std::vector<double> row{static_cast<double>(flow.steps()),
                              flow.time(),
                              dt,
                              static_cast<double>(last.solve.iterations),
                              last.solve.residual,
                              last.change / dt,
                              last.divergence,
                              flow.kinetic_energy() * fc.density};
      observe(row);
      if (ts) ts->append(row);
      last_row = row;
    }
    if (flow.time() >= next_field * (1.0 - 1e-12)) {
      fields.write();
      next_field += fc.field_interval;
    }
    if (progress.due()) {
      char extra[128];
      std::snprintf(extra, sizeof extra, "|du|/dt %.3g, %d pressure its", last.change / dt,
                    last.solve.iterations);
      progress.update(flow.steps(), flow.time(), extra);
    }
    if (fc.steady_tolerance > 0.0 && last.change / dt < fc.steady_tolerance) {
      stop = "steady";
      break;
    }
    if (fc.max_steps > 0 && flow.steps() >= fc.max_steps) {
      stop = "max_steps";
      break;
    }
  }
  progress.finish(flow.steps(), flow.time());
  if (fields.times.empty() || fields.times.back() != flow.time()) fields.write();
  for (const ProbeLine& line : fc.lines)
    write_probe_line(flow, line, fc.density, dir.root() / ("line_" + line.name + ".csv"));
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (root) {
    ts->close();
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
    s.set("cfd.first_dt_s", dt_first);
    s.set("cfd.stopped_by", stop);
    s.set("cfd.pressure_solver", flow.solver_method());
    s.set("cfd.pressure_iterations_mean",
          flow.steps() > 0 ? static_cast<double>(total_its) / flow.steps() : 0.0);
    s.set("cfd.pressure_iterations_max", max_its);
    s.set("cfd.final_change_rate_m_s2", last.change / std::max(dt_first, 1e-300));
    s.set("cfd.final_divergence_m_s", last.divergence);
    s.set("cfd.wall_time_s", wall);
    s.set("cfd.seconds_per_cell_step",
          wall / std::max(1.0, static_cast<double>(flow.steps()) * grid.total_cells()));
    for (std::size_t c = 8; c < columns.size() && c < last_row.size(); ++c)
      s.set("cfd.last." + columns[c].name, last_row[c]);
    s.write(dir.summary_json());
    if (!ctx.nested) {
      std::printf("pstac: cfd %ld steps to t = %.4g s (%s), %.1f pressure iterations per step "
                  "(max %d), max |div u| %.2g m/s, %.1f s wall\n",
                  flow.steps(), flow.time(), stop.c_str(),
                  flow.steps() ? static_cast<double>(total_its) / flow.steps() : 0.0, max_its,
                  last.divergence, wall);
      std::printf("pstac: results in %s\n", dir.root().c_str());
    }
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
