// Scenario "point_load": fill, compact, hold, bond, release and relax a core in its mould (or
// load one from a sample file), then press it between two D5731 platens at a displacement
// rate until the load drops (thesis §10.2.3, eqs. 10.8-10.9).
#include "scenarios/point_load.hpp"

#include "core/error.hpp"
#include "dem/gather.hpp"
#include "io/atomic_file.hpp"
#include "io/sample_file.hpp"
#include "parallel/gather.hpp"
#include "scenarios/dem_run.hpp"
#include "scenarios/dem_run_record.hpp"
#include "scenarios/point_load_setup.hpp"
#include "scenarios/sample_source.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <sstream>

namespace pstac::scenarios {

namespace {

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "point_load";
  s.help = "ASTM D5731 point-load test of a bonded core: sample preparation in a mould, then "
           "displacement-controlled loading between two platens to failure; P, I_s, sigma_c.";
  add_dem_schema(s);
  add_point_load_schema(s);
  return s;
}

// Eq. 10.8: I_s = P / D^2 (NaN without a platen distance).
double strength_index(double P, double D) {
  return D > 0.0 ? P / (D * D) : std::nan("");
}

struct LoadRow {
  double time, displacement, load, load_moving, distance;
  long intact, broken;
};

struct Result {
  std::vector<LoadRow> curve;
  bool failed = false;
  bool dropping = false;   // the load is below the failure threshold (at the last sample)
  LoadRow peak{};          // the row of the largest load
  long broken_before = 0;  // bonds broken before loading (release, relaxation)
  long bonds_at_start = 0; // intact when loading began
  // At bonding (a sample made here): the piston's height above the floor and its stress.
  double pressed_height = std::nan(""), stress_at_bonding = std::nan("");
  double floor_stress_at_bonding = std::nan("");
  double wall_seconds = 0.0;
};

// The load of each platen along the loading axis, averaged over the steps since the last
// sample (one step's contact force is noisy; the mean over an interval is what a load cell
// with its own bandwidth reads).
class LoadProbe {
public:
  explicit LoadProbe(const PointLoadSetup& s) : s_(s) {}
  void add() {
    sum_[0] += dot(s_.fixed->local_force(), s_.axis);
    sum_[1] -= dot(s_.moving->local_force(), s_.axis);
    ++steps_;
  }
  // Collective: the means over the ranks' steps since the last call.
  std::pair<double, double> take(MPI_Comm comm) {
    double v[3] = {sum_[0], sum_[1], static_cast<double>(steps_)};
    MPI_Allreduce(MPI_IN_PLACE, v, 2, MPI_DOUBLE, MPI_SUM, comm);
    sum_[0] = sum_[1] = 0.0;
    steps_ = 0;
    const double n = std::max(v[2], 1.0);
    return {v[0] / n, v[1] / n};
  }

private:
  const PointLoadSetup& s_;
  double sum_[2] = {0.0, 0.0};
  long steps_ = 0;
};

// Loads a sample file into the solver: its mould must be this configuration's.
void load_checked_sample(const config::Config& cfg, PointLoadSetup& s) {
  const io::SampleGeometry g = scenarios::load_sample(cfg, "point_load", *s.dem.solver);
  if (norm(g.base - s.core.base) > 1e-9 || std::abs(g.radius - s.core.radius) > 1e-9 ||
      std::abs(g.height - s.core.height) > 1e-9)
    throw CollectiveInputError(
        fmt::format("{}: the sample was made in another mould (radius {:.4g} mm, "
                    "height {:.4g} mm at z = {:.4g} mm); this configuration's fill "
                    "and core_height give {:.4g}, {:.4g}, {:.4g} mm",
                    cfg.where("point_load", "sample"), g.radius * 1e3, g.height * 1e3,
                    g.base.z * 1e3, s.core.radius * 1e3, s.core.height * 1e3, s.core.base.z * 1e3));
}

std::string curve_csv(const Result& r) {
  std::ostringstream o;
  o.precision(9);
  o << "# pstac point_load: load against the moving platen's travel since loading began\n"
       "# load: on the fixed platen (the load cell); load_moving: on the moving one; both the "
       "mean over the sample interval\n"
       "# time [s], displacement [m], load [N], load_moving [N], platen_distance [m], bonds\n"
       "time,displacement,load,load_moving,platen_distance,bonds_intact,bonds_broken\n";
  for (const LoadRow& w : r.curve)
    o << w.time << ',' << w.displacement << ',' << w.load << ',' << w.load_moving << ','
      << w.distance << ',' << w.intact << ',' << w.broken << '\n';
  return o.str();
}

// Every rank's bond breaks, on rank 0, as CSV (the fracture).
std::string fracture_csv(const dem::BondSet& bonds, MPI_Comm comm) {
  std::vector<double> mine;
  for (const dem::BondBreak& b : bonds.breaks())
    mine.insert(mine.end(), {b.x.x, b.x.y, b.x.z, b.time, b.tension ? 1.0 : 0.0});
  const std::vector<double> all = parallel::gather_doubles(mine, comm, 0);
  std::ostringstream o;
  o.precision(9);
  o << "# pstac point_load: where and when each bond broke (m, s), and how\nx,y,z,time,mode\n";
  for (std::size_t k = 0; k + 5 <= all.size(); k += 5)
    o << all[k] << ',' << all[k + 1] << ',' << all[k + 2] << ',' << all[k + 3] << ','
      << (all[k + 4] != 0.0 ? "tension" : "shear") << '\n';
  return o.str();
}

std::string grains_csv(const dem::GatheredParticles& P) {
  std::ostringstream o;
  o.precision(9);
  o << "# pstac point_load: the grains at the end of the test\nx,y,z,radius\n";
  for (std::size_t i = 0; i < P.size(); ++i)
    o << P.x[i].x << ',' << P.x[i].y << ',' << P.x[i].z << ',' << P.radius[i] << '\n';
  return o.str();
}

void write_results(const PointLoadSetup& s, const Result& r, io::Summary& summary,
                   const io::RunDirectory& dir, MPI_Comm comm, bool chatty) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const double P = r.peak.load, D = r.peak.distance, is = strength_index(P, D);
  summary.set("point_load.loading", s.loading);
  summary.set("point_load.axis", std::vector<double>{s.axis.x, s.axis.y, s.axis.z});
  summary.set("point_load.centre_m", std::vector<double>{s.centre.x, s.centre.y, s.centre.z});
  summary.set("point_load.core_diameter_m", 2.0 * s.core.radius);
  summary.set("point_load.core_height_m", s.core.height);
  summary.set("point_load.loading_rate_m_per_s", s.loading_rate);
  summary.set("point_load.failed", r.failed);
  summary.set("point_load.failure_load_N", P);
  summary.set("point_load.failure_displacement_m", r.peak.displacement);
  summary.set("point_load.platen_distance_m", D);
  summary.set("point_load.strength_index_Pa", is);
  summary.set("point_load.k_factor", s.k_factor);
  summary.set("point_load.ucs_Pa", s.k_factor * is);
  summary.set("point_load.bonds_at_loading", r.bonds_at_start);
  if (std::isfinite(r.pressed_height)) {
    summary.set("point_load.pressed_height_m", r.pressed_height);
    summary.set("point_load.stress_at_bonding_Pa", r.stress_at_bonding);
    summary.set("point_load.floor_stress_at_bonding_Pa", r.floor_stress_at_bonding);
  }
  summary.set("point_load.bonds_broken_before_loading", r.broken_before);
  const std::string frac = fracture_csv(*s.dem.bonds.set, comm);
  const dem::GatheredParticles G = dem::gather_owned(*s.dem.solver, 0);
  if (rank != 0) return;
  io::write_text_atomic(dir.root() / "load_displacement.csv", curve_csv(r));
  io::write_text_atomic(dir.root() / "fracture.csv", frac);
  io::write_text_atomic(dir.root() / "grains_final.csv", grains_csv(G));
  summary.write(dir.summary_json());
  if (!chatty) return;
  if (r.failed)
    std::printf("pstac: point load: failed at P = %.4g N after %.4g mm, D = %.4g mm: I_s = %.4g "
                "MPa, sigma_c = %.4g MPa (k = %.3g)\n",
                P, r.peak.displacement * 1e3, D * 1e3, is * 1e-6, s.k_factor * is * 1e-6,
                s.k_factor);
  else
    std::printf("pstac: point load: no failure within %.4g mm; peak P = %.4g N\n",
                s.max_displacement * 1e3, P);
  std::printf("pstac: results in %s (plot: scripts/plot_point_load.py %s)\n", dir.root().c_str(),
              dir.root().c_str());
}

Result run_point_load(const config::Config& cfg, const RunContext& ctx) {
  PointLoadSetup s = build_point_load(cfg, ctx.comm);
  dem::Solver& solver = *s.dem.solver;
  io::RunDirectory dir(cfg.string("output", "dir"), ctx.comm);
  if (!s.sample.empty()) load_checked_sample(cfg, s);
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const bool root = rank == 0, chatty = root && !ctx.quiet && !ctx.nested;
  if (chatty)
    std::printf("pstac: point_load: %s loading of a %.4g x %.4g mm core at %.4g mm/s; %s\n",
                s.loading.c_str(), 2e3 * s.core.radius, 1e3 * s.core.height, s.loading_rate * 1e3,
                s.sample.empty()
                    ? fmt::format("compaction to t = {:.4g} s, bonding at {:.4g} s, free at "
                                  "{:.4g} s",
                                  s.times.compaction_end, s.times.bond, s.times.load_start)
                          .c_str()
                    : ("sample from " + s.sample).c_str());
  Result r;
  LoadProbe probe(s);
  double t_load = std::numeric_limits<double>::infinity();
  double low_since = -1.0; // travel at which the load fell below the failure threshold
  const double dt = solver.settings().dt;
  bool pressed_recorded = !s.sample.empty();
  const auto after_step = [&] {
    if (!pressed_recorded && !s.dem.bonds.pending) {
      // The step that bonded: the piston's and the floor's push of that step (the tube's
      // friction carries the difference) and where the piston stands.
      double push[2] = {s.piston->local_force().z, -s.floor->local_force().z};
      MPI_Allreduce(MPI_IN_PLACE, push, 2, MPI_DOUBLE, MPI_SUM, ctx.comm);
      const double area = M_PI * s.core.radius * s.core.radius;
      r.pressed_height = s.piston->motion().pose().position.z - s.core.base.z;
      r.stress_at_bonding = push[0] / area;
      r.floor_stress_at_bonding = push[1] / area;
      pressed_recorded = true;
      if (chatty)
        std::printf(
            "pstac: point_load: bonded at a height of %.4g mm, the piston pressing %.4g "
            "kPa%s, the floor %.4g kPa\n",
            r.pressed_height * 1e3, r.stress_at_bonding * 1e-3,
            s.servo ? fmt::format(" (target {:.4g})", s.servo->target_force() / area * 1e-3).c_str()
                    : "",
            r.floor_stress_at_bonding * 1e-3);
      const double target = s.servo ? s.servo->target_force() : 0.0;
      if (root && s.servo && std::abs(push[0] - target) > 0.05 * target)
        std::printf("pstac: point_load: warning: the piston's stress at bonding is %.3g of "
                    "confining_pressure; the servo had not settled (a longer hold_time lets it)\n",
                    push[0] / target);
    }
    if (std::isinf(t_load) && solver.time + 0.5 * dt >= s.times.load_start) {
      // The test starts from rest: the release leaves the free core drifting and ringing a
      // little, and with no gravity to seat it a drift would carry it into a platen.
      for (const std::int32_t i : solver.owned_indices())
        solver.particles.v[i] = solver.particles.w[i] = {};
      if (s.sample.empty()) io::write_sample(solver, dir.root() / "sample.h5", s.core);
      dem::BondSet& b = *s.dem.bonds.set;
      b.reduce(ctx.comm);
      r.bonds_at_start = b.counts().intact;
      r.broken_before = b.counts().broken_tension + b.counts().broken_shear;
      t_load = plan_loading(s, solver);
      if (chatty)
        std::printf("pstac: point_load: %ld bonds; the platens close in; loading from t = %.6g "
                    "s\n",
                    r.bonds_at_start, t_load);
    }
    if (solver.time + 0.5 * dt >= t_load) probe.add();
  };
  const auto stop_when = [&](const RunState&) {
    if (!(solver.time + 0.5 * dt >= t_load)) return false;
    const auto [fixed, moving] = probe.take(ctx.comm);
    const dem::BondCounts& b = s.dem.bonds.set->counts();
    const double t = solver.time;
    const double travel = s.moving_motion->travel_at(t) - s.moving_motion->travel_at(t_load);
    const double distance =
        s.moving_tip + s.fixed_tip - s.moving_motion->travel_at(t) - s.fixed_motion->travel_at(t);
    const long broken = b.broken_tension + b.broken_shear - r.broken_before;
    r.curve.push_back({t, travel, fixed, moving, distance, b.intact, broken});
    if (fixed > r.peak.load) r.peak = r.curve.back();
    // A drop counts once both platens can have touched (each stops `clearance` short) and the
    // sample has broken bonds, and only while it lasts: a grain chipped off under a tip drops
    // the load for a moment, a fractured core for good. Failure is a load below the threshold
    // over `confirm_displacement` of travel.
    const bool low = broken > 0 && r.peak.displacement > 2.0 * s.clearance &&
                     fixed < (1.0 - s.load_drop) * r.peak.load;
    if (!low) low_since = -1.0;
    if (low && low_since < 0.0) low_since = travel;
    r.failed = low && travel - low_since >= s.confirm_displacement;
    r.dropping = low; // a drop still under way when the travel ends counts too
    return r.failed;
  };
  io::Summary summary;
  const DemRunResult run = run_dem(cfg, ctx, s.dem, dir, summary, after_step, stop_when);
  r.wall_seconds = run.wall_seconds;
  r.failed = r.failed || r.dropping;
  if (std::isinf(t_load))
    throw InputError(fmt::format("{}: the run ended at t = {:.4g} s, before the test began "
                                 "(t = {:.4g} s)",
                                 cfg.where("simulation", "duration"), solver.time,
                                 s.times.load_start));
  write_results(s, r, summary, dir, ctx.comm, chatty);
  return r;
}

} // namespace

const config::Schema& point_load_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

int point_load_run(const config::Config& cfg, const RunContext& ctx) {
  run_point_load(cfg, ctx);
  return 0;
}

int point_load_check(const config::Config& cfg, const RunContext& ctx) {
  PointLoadSetup s = build_point_load(cfg, ctx.comm);
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  if (rank == 0) {
    const double dt = s.dem.solver->settings().dt;
    std::printf("pstac: check: dt = %.4g s (%.3g of the collision time %.4g s); compaction to "
                "t = %.4g s, bonding at %.4g s, test from %.4g s, at most %.4g s; nothing "
                "written\n",
                dt, dt / s.dem.collision_time, s.dem.collision_time, s.times.compaction_end,
                s.times.bond, s.times.load_start, s.dem.duration);
  }
  return 0;
}

const std::vector<OutputSpec>& point_load_outputs() {
  static const std::vector<OutputSpec> list = {
      {"failure_load", config::Dim::Force, "P: the peak load on the fixed platen"},
      {"platen_distance", config::Dim::Length, "D: the platens' distance at the peak"},
      {"strength_index", config::Dim::Pressure, "I_s = P / D^2 (eq. 10.8)"},
      {"ucs", config::Dim::Pressure, "sigma_c = k I_s (eq. 10.9)"},
  };
  return list;
}

Outputs point_load_measure(const config::Config& cfg, const RunContext& ctx) {
  const Result r = run_point_load(cfg, ctx);
  const double is = strength_index(r.peak.load, r.peak.distance);
  return {{"failure_load", r.peak.load},
          {"platen_distance", r.peak.distance},
          {"strength_index", is},
          {"ucs", is * cfg.real("point_load", "k_factor")}};
}

} // namespace pstac::scenarios
