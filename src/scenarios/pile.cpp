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
  };
  return s;
}

// Rank 0 measures the whole pile; the others return an empty (invalid) result and no mass.
dem::ReposeResult measure_pile(const config::Config& cfg, const dem::Solver& solver,
                               double& pile_mass) {
  std::vector<Vec3> x;
  std::vector<double> r;
  pile_mass = 0.0;
  const double vmax = cfg.real("pile", "settled_speed");
  const double base = cfg.real("pile", "base_z");
  const dem::GatheredParticles P = dem::gather_owned(solver, 0);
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

PileOutcome run_pile(const config::Config& cfg, const RunContext& ctx) {
  DemSetup setup = build_dem(cfg, ctx.comm);
  io::RunDirectory dir(cfg.string("output", "dir"), ctx.comm);
  io::Summary summary;
  const DemRunResult run = run_dem(cfg, ctx, setup, dir, summary);

  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  double pile_mass = 0.0;
  dem::ReposeResult pile = measure_pile(cfg, *setup.solver, pile_mass);
  // A pile still being poured has no angle of repose yet.
  long requested = 0, inserted = 0;
  bool poured = true;
  for (const auto& ins : setup.solver->inserters()) {
    poured = poured && ins.finished();
    requested += ins.requested();
    inserted += ins.inserted();
  }
  if (!poured) pile.valid = false;
  summary.set("repose.pour_finished", poured);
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
      else if (pile.valid)
        std::printf("pstac: angle of repose %.2f deg (sector spread %.2f deg, standard error "
                    "%.2f deg) from %d particles\n",
                    pile.angle_deg, pile.std_deg, pile.stderr_deg, pile.particles);
      else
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
