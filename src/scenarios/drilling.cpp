// Scenario "drilling" (thesis ch. 11): the bit, pressed by the WoB and turning, drills the core
// until it is target_depth deep; depth against time, the rate of penetration (RoP), the torque
// on bit, the mechanical specific energy (MSE, Teale 1965) and the cuttings.
#include "scenarios/drilling.hpp"

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "scenarios/dem_run.hpp"
#include "scenarios/dem_run_record.hpp"
#include "scenarios/drilling_setup.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <unordered_set>

namespace pstac::scenarios {

namespace {

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "drilling";
  s.help = "A drag bit under a constant weight on bit drills a bonded core held in a sleeve: "
           "depth, rate of penetration, torque, mechanical specific energy, cuttings.";
  add_dem_schema(s);
  add_drilling_schema(s);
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

Result run_drilling(const config::Config& cfg, const RunContext& ctx) {
  DrillingSetup s = build_drilling(cfg, ctx.comm);
  io::RunDirectory dir(cfg.string("output", "dir"), ctx.comm);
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
  const auto stop_when = [&](const RunState&) {
    const dem::BondSet& bonds = *s.dem.bonds.set;
    const std::unordered_set<std::int64_t> bonded = bonds.bonded_grains();
    long loose = 0;
    for (const std::int32_t i : solver.owned_indices())
      loose += !bonded.count(solver.particles.gid[i]);
    MPI_Allreduce(MPI_IN_PLACE, &loose, 1, MPI_LONG, MPI_SUM, ctx.comm);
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
  run_dem(cfg, ctx, s.dem, dir, summary, {}, stop_when);
  summarise(s, r);
  summary.set("drilling.wob_N", s.wob);
  summary.set("drilling.rpm", s.omega * 60.0 / (2.0 * M_PI));
  summary.set("drilling.bit_diameter_m", 2.0 * s.bit_radius);
  summary.set("drilling.target_depth_m", s.target_depth);
  summary.set("drilling.reached", r.reached);
  summary.set("drilling.time_to_depth_s", r.time_to_depth);
  summary.set("drilling.rate_of_penetration_m_per_s", r.rop);
  summary.set("drilling.torque_N_m", r.torque);
  summary.set("drilling.mse_Pa", r.mse);
  summary.set("drilling.cuttings", r.cuttings);
  if (root) {
    io::write_text_atomic(dir.root() / "drilling.csv", rows_csv(r));
    summary.write(dir.summary_json());
    if (chatty) {
      if (r.reached)
        std::printf("pstac: drilling: %.4g mm deep at t = %.4g s; RoP %.4g mm/s, torque %.4g N "
                    "m, MSE %.4g kPa, %ld cuttings\n",
                    s.target_depth * 1e3, r.time_to_depth, r.rop * 1e3, r.torque, r.mse * 1e-3,
                    r.cuttings);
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
