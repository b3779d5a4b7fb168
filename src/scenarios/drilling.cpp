// Scenario "drilling" (thesis ch. 11): the bit, pressed by the WoB and turning, drills the core
// until it is target_depth deep; depth against time, the rate of penetration (RoP), the torque
// on bit, the mechanical specific energy (MSE, Teale 1965) and the cuttings.
#include "scenarios/drilling.hpp"

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/vtk_surface.hpp"
#include "scenarios/dem_run.hpp"
#include "scenarios/dem_run_record.hpp"
#include "scenarios/drilling_setup.hpp"
#include "scenarios/run_fluid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <sstream>

namespace pstac::scenarios {

namespace {

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "drilling";
  s.help = "A drag bit under a constant weight on bit drills a bonded core held in a sleeve: "
           "depth, rate of penetration, torque, mechanical specific energy, cuttings.";
  add_dem_schema(s);
  add_drilling_schema(s);
  if (fluid_plugin().add_optional_schema) fluid_plugin().add_optional_schema(s);
  return s;
}

struct Row {
  double time, depth, speed, force, torque;
  long cuttings;
};

struct Result {
  std::vector<Row> rows;
  bool reached = false;
  double time_to_depth = std::nan("");
  double rop = 0.0, torque = 0.0, mse = 0.0;
  long cuttings = 0;
};

// The least-squares slope of depth against time over the rows after the bit has met the rock
// and cut a first tenth of the target: the steady rate, not the first touch.
void summarise(const DrillingSetup& s, Result& r) {
  std::vector<const Row*> steady;
  for (const Row& w : r.rows)
    if (w.depth > 0.1 * s.target_depth) steady.push_back(&w);
  if (steady.size() >= 3) {
    double st = 0, sd = 0, stt = 0, std_ = 0, tq = 0;
    const double n = static_cast<double>(steady.size());
    for (const Row* w : steady) {
      st += w->time;
      sd += w->depth;
      stt += w->time * w->time;
      std_ += w->time * w->depth;
      tq += std::fabs(w->torque);
    }
    r.rop = (n * std_ - st * sd) / (n * stt - st * st);
    r.torque = tq / n;
  }
  const double area = M_PI * s.bit_radius * s.bit_radius;
  r.mse = r.rop > 0.0 ? s.wob / area + s.omega * r.torque / (area * r.rop) : std::nan("");
  if (!r.rows.empty()) r.cuttings = r.rows.back().cuttings;
}

std::string rows_csv(const Result& r) {
  std::ostringstream o;
  o.precision(9);
  o << "# pstac drilling: the bit's depth below the core's top, its speed down, the rock's "
       "force on it (up), the torque on it about its axis, the grains cut loose\n"
       "# time [s], depth [m], speed [m/s], force [N], torque [N m], cuttings\n"
       "time,depth,speed,force,torque,cuttings\n";
  for (const Row& w : r.rows)
    o << w.time << ',' << w.depth << ',' << w.speed << ',' << w.force << ',' << w.torque << ','
      << w.cuttings << '\n';
  return o.str();
}

// The bit's Archard wear per triangle (volume, and depth = volume / area), over the ranks.
struct Wear {
  std::vector<double> volume, depth, area;
  double total = 0.0, deepest = 0.0;
};

Wear bit_wear(const mesh::MeshBody& bit, MPI_Comm comm) {
  Wear w;
  w.volume = bit.wear_volume(comm);
  const mesh::TriMesh& m = bit.reference();
  for (int t = 0; t < m.num_triangles(); ++t) {
    const mesh::Tri& c = m.triangle(t);
    const double area =
        0.5 * norm(cross(m.vertex(c[1]) - m.vertex(c[0]), m.vertex(c[2]) - m.vertex(c[0])));
    w.area.push_back(area);
    w.depth.push_back(area > 0.0 ? w.volume[t] / area : 0.0);
    w.total += w.volume[t];
    w.deepest = std::max(w.deepest, w.depth.back());
  }
  return w;
}

// bit_wear.vtk (the bit at its start with the worn volume and depth per triangle, for
// ParaView) and bit_wear.csv (per triangle: centroid, area, volume, depth).
void write_wear(const io::RunDirectory& dir, const mesh::MeshBody& bit, const Wear& w) {
  const mesh::TriMesh& m = bit.reference();
  io::write_vtk_surface(dir.root() / "bit_wear.vtk", "pstac drilling: Archard wear of the bit",
                        m.vertices(), m.triangles(),
                        {{"wear_volume", w.volume}, {"wear_depth", w.depth}});
  std::ostringstream o;
  o.precision(9);
  o << "# pstac drilling: Archard wear of each of the bit's triangles (at the bit's start)\n"
       "# centroid [m], area [m2], volume [m3], depth = volume / area [m]\n"
       "triangle,x,y,z,area,volume,depth\n";
  for (int t = 0; t < m.num_triangles(); ++t) {
    const mesh::Tri& c = m.triangle(t);
    const Vec3 g = (m.vertex(c[0]) + m.vertex(c[1]) + m.vertex(c[2])) * (1.0 / 3.0);
    o << t << ',' << g.x << ',' << g.y << ',' << g.z << ',' << w.area[t] << ',' << w.volume[t]
      << ',' << w.depth[t] << '\n';
  }
  io::write_text_atomic(dir.root() / "bit_wear.csv", o.str());
}

// fluid = coupled: what it needs, before anything is built.
void check_coupled_fluid(const config::Config& cfg) {
  if (!fluid_plugin().make)
    throw CollectiveInputError(cfg.where("drilling", "fluid") +
                               ": coupled needs a pstac built with the CFD module (PETSc)");
  if (!cfg.section_given("grid") || !cfg.section_given("coupling"))
    throw CollectiveInputError(cfg.where("drilling", "fluid") +
                               ": coupled needs the fluid's sections [grid], [fluid], [boundary] "
                               "and [coupling] (as scenario coupled has them)");
}

Result run_drilling(const config::Config& cfg, const RunContext& ctx) {
  const bool coupled = cfg.string("drilling", "fluid") == "coupled";
  if (coupled) check_coupled_fluid(cfg);
  DrillingSetup s = build_drilling(cfg, ctx.comm);
  // The grains in the coupling module's fluid.
  const std::unique_ptr<RunFluid> fluid = coupled ? fluid_plugin().make(cfg, ctx, s.dem) : nullptr;
  io::RunDirectory dir(cfg.string("output", "dir"), ctx.comm);
  if (fluid) fluid->open(dir);
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const bool root = rank == 0, chatty = root && !ctx.quiet && !ctx.nested;
  dem::Solver& solver = *s.dem.solver;
  // The blades' edges start bit_start above the top; the depth is how far below it they are.
  const double start_gap = s.bit->mesh().lo().z - s.rock_top;
  if (chatty)
    std::printf("pstac: drilling: WoB %.4g N, %.4g rpm, bit %.4g mm across; target depth %.4g "
                "mm; the blades start %.4g mm above the core\n",
                s.wob, s.omega * 60.0 / (2.0 * M_PI), 2e3 * s.bit_radius, s.target_depth * 1e3,
                start_gap * 1e3);
  Result r;
  double receded = 0.0; // the largest step of the bit's worn surface (move_worn_vertices)
  const auto stop_when = [&](const RunState&) {
    if (s.move_worn) receded = std::max(receded, s.bit->move_worn_vertices(ctx.comm));
    const long loose = loose_grains(solver, *s.dem.bonds.set);
    const double depth = -(s.bit_motion->axial_travel()) - start_gap;
    r.rows.push_back({solver.time, depth, -s.bit_motion->axial_speed(), s.bit->force().z,
                      s.bit->torque().z, loose - s.loose_at_start});
    if (depth >= s.target_depth) {
      r.reached = true;
      r.time_to_depth = solver.time;
    }
    return r.reached;
  };
  io::Summary summary;
  std::function<void()> after_step;
  if (fluid) after_step = [&] { fluid->after_dem_step(); };
  run_dem(cfg, ctx, s.dem, dir, summary, after_step, stop_when);
  if (fluid) fluid->close(summary);
  summarise(s, r);
  summary.set("drilling.wob_N", s.wob);
  summary.set("drilling.rpm", s.omega * 60.0 / (2.0 * M_PI));
  summary.set("drilling.bit_diameter_m", 2.0 * s.bit_radius);
  summary.set("drilling.target_depth_m", s.target_depth);
  summary.set("drilling.reached", r.reached);
  if (s.move_worn) summary.set("drilling.wear_largest_recession_step_m", receded);
  summary.set("drilling.time_to_depth_s", r.time_to_depth);
  summary.set("drilling.rate_of_penetration_m_per_s", r.rop);
  summary.set("drilling.torque_N_m", r.torque);
  summary.set("drilling.mse_Pa", r.mse);
  summary.set("drilling.cuttings", r.cuttings);
  summary.set("drilling.fluid", cfg.string("drilling", "fluid"));
  summary.set("drilling.film_damping_N_s_per_m", s.film_damping);
  summary.set("drilling.film_force_N", s.film_damping * r.rop); // at the steady RoP
  const Wear wear = bit_wear(*s.bit, ctx.comm);
  summary.set("drilling.wear_volume_m3", wear.total);
  summary.set("drilling.wear_depth_max_m", wear.deepest);
  if (root) {
    io::write_text_atomic(dir.root() / "drilling.csv", rows_csv(r));
    write_wear(dir, *s.bit, wear);
    summary.write(dir.summary_json());
    if (chatty) {
      if (r.reached)
        std::printf("pstac: drilling: %.4g mm deep at t = %.4g s; RoP %.4g mm/s, torque %.4g N "
                    "m, MSE %.4g kPa, %ld cuttings; bit wear %.4g mm3 (deepest %.4g um)\n",
                    s.target_depth * 1e3, r.time_to_depth, r.rop * 1e3, r.torque, r.mse * 1e-3,
                    r.cuttings, wear.total * 1e9, wear.deepest * 1e6);
      else
        std::printf("pstac: drilling: the bit did not reach %.4g mm (%.4g mm at t = %.4g s); "
                    "RoP %.4g mm/s\n",
                    s.target_depth * 1e3, r.rows.empty() ? 0.0 : r.rows.back().depth * 1e3,
                    solver.time, r.rop * 1e3);
      std::printf("pstac: results in %s (plot: scripts/plot_drilling.py %s)\n", dir.root().c_str(),
                  dir.root().c_str());
    }
  }
  return r;
}

} // namespace

const config::Schema& drilling_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

int drilling_run(const config::Config& cfg, const RunContext& ctx) {
  run_drilling(cfg, ctx);
  return 0;
}

const std::vector<OutputSpec>& drilling_outputs() {
  static const std::vector<OutputSpec> list = {
      {"time_to_depth", config::Dim::Time, "time for the bit to reach target_depth"},
      {"rate_of_penetration", config::Dim::Velocity, "RoP: steady slope of depth against time"},
      {"torque", config::Dim::None, "mean torque on bit, N m"},
      {"mse", config::Dim::Pressure, "mechanical specific energy (Teale)"},
      {"cuttings", config::Dim::None, "grains cut loose (no bond left)"},
  };
  return list;
}

Outputs drilling_measure(const config::Config& cfg, const RunContext& ctx) {
  const Result r = run_drilling(cfg, ctx);
  return {{"time_to_depth", r.time_to_depth},
          {"rate_of_penetration", r.rop},
          {"torque", r.torque},
          {"mse", r.mse},
          {"cuttings", static_cast<double>(r.cuttings)}};
}

} // namespace pstac::scenarios
