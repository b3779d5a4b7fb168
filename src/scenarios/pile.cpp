// Scenario "pile": particles poured or dropped onto a plate form a heap; its angle of repose
// is measured from the free surface at the end of the run.
#include "scenarios/pile.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "dem/gather.hpp"
#include "dem/repose_angle.hpp"
#include "io/timeseries_csv.hpp"
#include "scenarios/dem_check.hpp"
#include "scenarios/dem_run.hpp"
#include "scenarios/dem_run_record.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mpi.h>

namespace pstac::scenarios {

namespace {

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "pile";
  s.help = "Particles poured onto a plate form a pile; the angle of repose is measured.";
  add_dem_schema(s);
  auto& pile = s.section("pile");
  pile.help = "Measurement of the pile at the end of the run.";
  auto k = [](std::string name, config::Dim dim, std::string def, std::string help, double lo,
              double hi) {
    return config::key(std::move(name), config::Type::Real, dim, std::move(def), std::move(help),
                       lo, hi);
  };
  pile.keys = {
      k("base_z", config::Dim::Length, "0", "Height of the surface the pile stands on.", -1e9, 1e9),
      k("settled_speed", config::Dim::Velocity, "0.05m/s",
        "Particles faster than this (still bouncing or rolling away) are not part of the pile.", 0,
        1e9),
      k("sectors", config::Dim::None, "8",
        "Azimuthal sectors for the flank fits (even: both "
        "flanks of every diameter).",
        2, 64),
      k("fit_low", config::Dim::None, "0.15", "Lower end of the flank fit, fraction of height.", 0,
        1),
      k("fit_high", config::Dim::None, "0.85", "Upper end of the flank fit, fraction of height.", 0,
        1),
      k("rest_check_interval", config::Dim::Time, "0",
        "Once the pour has finished, measure the pile this often and end the run when its angle "
        "has changed by less than rest_tolerance since the last check (0: measure only at the "
        "end of the duration, which is then the limit).",
        0, 1e9),
      k("rest_tolerance", config::Dim::Angle, "0.2deg",
        "The pile is at rest when its angle stayed within this band for rest_checks intervals.", 0,
        1.5),
      k("rest_checks", config::Dim::None, "2",
        "Consecutive intervals the angle must stay within rest_tolerance (a creeping pile can "
        "pause for one interval between avalanches).",
        1, 100),
  };
  return s;
}

// Rank 0 measures the whole pile from the gathered particles; the others get an empty
// (invalid) result and no mass.
dem::ReposeResult measure_pile(const config::Config& cfg, const dem::GatheredParticles& P,
                               double& pile_mass) {
  std::vector<Vec3> x;
  std::vector<double> r;
  pile_mass = 0.0;
  const double vmax = cfg.real("pile", "settled_speed");
  const double base = cfg.real("pile", "base_z");
  for (std::size_t i = 0; i < P.size(); ++i) {
    if ((P.flags[i] & dem::kFixed) || norm(P.v[i]) > vmax || P.x[i].z < base) continue;
    x.push_back(P.x[i]);
    r.push_back(P.radius[i]);
    pile_mass += P.mass[i];
  }
  return dem::repose_angle(x, r, base, static_cast<int>(cfg.real("pile", "sectors")),
                           cfg.real("pile", "fit_low"), cfg.real("pile", "fit_high"));
}

// The scalar part of a result from rank 0 to every rank.
void broadcast_scalars(dem::ReposeResult& r, double& pile_mass, MPI_Comm comm) {
  double v[8] = {r.angle_deg,
                 r.std_deg,
                 r.stderr_deg,
                 r.base_radius,
                 r.apex.z,
                 r.valid ? 1.0 : 0.0,
                 static_cast<double>(r.particles),
                 pile_mass};
  MPI_Bcast(v, 8, MPI_DOUBLE, 0, comm);
  r.angle_deg = v[0];
  r.std_deg = v[1];
  r.stderr_deg = v[2];
  r.base_radius = v[3];
  r.apex.z = v[4];
  r.valid = v[5] != 0.0;
  r.particles = static_cast<int>(v[6]);
  pile_mass = v[7];
  int n = static_cast<int>(r.sector_deg.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, comm);
  r.sector_deg.resize(static_cast<std::size_t>(n));
  MPI_Bcast(r.sector_deg.data(), n, MPI_DOUBLE, 0, comm);
}

// Whether every inserter has placed all its particles (the same answer on every rank).
bool pour_finished(const dem::Solver& solver) {
  for (const auto& ins : solver.inserters())
    if (!ins.finished()) return false;
  return true;
}

// The rest check of [pile] rest_check_interval: after the pour, the pile is measured at that
// interval; it is at rest when its last rest_checks + 1 measurements lie within a band of
// rest_tolerance. A pure Coulomb slider (the thesis model) cannot hold a static tangential
// force, so such a pile creeps and may never pass: the run then ends at its duration with
// at_rest = false.
struct RestCheck {
  double interval = 0.0, tolerance = 0.0;
  std::size_t checks = 2;
  double next = 0.0, band = -1.0;
  std::vector<double> angles; // the last checks + 1 valid measurements
  bool at_rest = false;

  bool operator()(const config::Config& cfg, const RunState& state, MPI_Comm comm, bool print) {
    const dem::Solver& solver = state.solver();
    if (interval <= 0.0 || solver.time + 1e-12 < next || !pour_finished(solver)) return false;
    next = solver.time + interval;
    double mass = 0.0;
    dem::ReposeResult r = measure_pile(cfg, dem::gather_store(state.owned(), comm, 0), mass);
    broadcast_scalars(r, mass, comm);
    if (!r.valid)
      angles.clear();
    else
      angles.push_back(r.angle_deg);
    if (angles.size() > checks + 1) angles.erase(angles.begin());
    band = angles.size() == checks + 1 ? *std::max_element(angles.begin(), angles.end()) -
                                             *std::min_element(angles.begin(), angles.end())
                                       : -1.0;
    at_rest = band >= 0.0 && band < tolerance;
    if (print) {
      if (!r.valid)
        std::printf("pstac: rest check at t = %.4g s: no pile to measure yet\n", solver.time);
      else if (band < 0.0)
        std::printf("pstac: rest check at t = %.4g s: %.2f deg\n", solver.time, r.angle_deg);
      else
        std::printf("pstac: rest check at t = %.4g s: %.2f deg (within %.3f deg over %zu "
                    "checks)%s\n",
                    solver.time, r.angle_deg, band, checks, at_rest ? ": at rest" : "");
    }
    return at_rest;
  }
};

PileOutcome run_pile(const config::Config& cfg, const RunContext& ctx) {
  DemSetup setup = build_dem(cfg, ctx.comm);
  io::RunDirectory dir(cfg.string("output", "dir"), ctx.comm);
  io::Summary summary;
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  RestCheck rest;
  rest.interval = cfg.real("pile", "rest_check_interval");
  rest.tolerance = cfg.real("pile", "rest_tolerance") * 180.0 / M_PI;
  rest.checks = static_cast<std::size_t>(cfg.real("pile", "rest_checks"));
  const bool chatty = rank == 0 && !ctx.quiet && !ctx.nested;
  const auto at_rest = [&](const RunState& state) { return rest(cfg, state, ctx.comm, chatty); };
  const DemRunResult run = run_dem(cfg, ctx, setup, dir, summary, {}, at_rest);

  double pile_mass = 0.0;
  dem::ReposeResult pile = measure_pile(cfg, dem::gather_owned(*setup.solver, 0), pile_mass);
  // A pile still being poured has no angle of repose yet.
  long requested = 0, inserted = 0;
  for (const auto& ins : setup.solver->inserters()) {
    requested += ins.requested();
    inserted += ins.inserted();
  }
  const bool poured = pour_finished(*setup.solver);
  if (!poured) pile.valid = false;
  summary.set("repose.pour_finished", poured);
  summary.set("repose.measured_at_s", setup.solver->time);
  if (rest.interval > 0.0) {
    summary.set("repose.at_rest", run.stopped_early && rest.at_rest);
    summary.set("repose.rest_band_deg", rest.band);
  }
  summary.set("repose.valid", pile.valid);
  summary.set("repose.angle_deg", pile.angle_deg);
  summary.set("repose.std_deg", pile.std_deg);
  summary.set("repose.stderr_deg", pile.stderr_deg);
  summary.set("repose.sector_angles_deg", pile.sector_deg);
  summary.set("repose.particles_in_pile", pile.particles);
  summary.set("repose.pile_mass_kg", pile_mass);
  summary.set("repose.apex_height_m", pile.apex.z - cfg.real("pile", "base_z"));
  summary.set("repose.base_radius_m", pile.base_radius);
  if (rank == 0) {
    io::TimeSeriesWriter profile(dir.root() / "repose_profile.csv",
                                 {{"radius", "m"}, {"surface_height", "m"}});
    for (std::size_t i = 0; i < pile.profile_r.size(); ++i)
      profile.append({pile.profile_r[i], pile.profile_h[i]});
    profile.close();
    summary.write(dir.summary_json());
    if (!ctx.nested) {
      if (!poured)
        std::printf("pstac: the pour had not finished at the end of the run (%ld of %ld "
                    "particles inserted): no angle of repose; run longer\n",
                    inserted, requested);
      else if (pile.valid) {
        std::printf("pstac: angle of repose %.2f deg (sector spread %.2f deg, standard error "
                    "%.2f deg) from %d particles at t = %.4g s\n",
                    pile.angle_deg, pile.std_deg, pile.stderr_deg, pile.particles,
                    setup.solver->time);
        if (rest.interval > 0.0 && !(run.stopped_early && rest.at_rest))
          std::printf("pstac: warning: the pile had not come to rest by the end of the run (its "
                      "angle moved within %.3g deg over the last checks, tolerance %.3g deg): "
                      "the angle may still change; run longer\n",
                      rest.band, rest.tolerance);
      } else
        std::printf("pstac: no pile to measure (%d settled particles): see summary.json\n",
                    pile.particles);
      std::printf("pstac: results in %s\n", dir.root().c_str());
    }
  }
  PileOutcome out{pile, pile_mass, run.wall_seconds, dir.root().string()};
  broadcast_scalars(out.repose, out.pile_mass, ctx.comm);
  return out;
}

} // namespace

const config::Schema& pile_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

int pile_run(const config::Config& cfg, const RunContext& ctx) {
  run_pile(cfg, ctx);
  return 0;
}

int pile_check(const config::Config& cfg, const RunContext& ctx) {
  return check_dem(cfg, ctx);
}

PileOutcome pile_experiment(const config::Config& cfg, const RunContext& ctx) {
  return run_pile(cfg, ctx);
}

} // namespace pstac::scenarios
