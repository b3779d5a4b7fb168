// Scenario "spreading": the supply settles in front of the spreader, the spreader makes one pass
// at U (and ω), the layer settles, and a virtual profilometer measures it (thesis §7.3.4).
#include "scenarios/spreading.hpp"

#include "core/error.hpp"
#include "dem/gather.hpp"
#include "dem/layer_metrics.hpp"
#include "io/atomic_file.hpp"
#include "scenarios/dem_run.hpp"
#include "scenarios/dem_run_record.hpp"
#include "scenarios/spreading_setup.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <limits>
#include <mpi.h>
#include <sstream>

namespace pstac::scenarios {

namespace {

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "spreading";
  s.help = "A roller or blade spreads one powder layer over a flat or rough substrate; the "
           "layer's mass, thickness, throughput, roughness, porosity and coverage are measured.";
  add_dem_schema(s);
  add_spreading_schema(s);
  return s;
}

struct Layer {
  dem::LayerMetrics m;
  std::vector<double> before, after; // top-surface maps at the start of the pass and the end
  double heap_mass = 0.0;            // still ahead of the spreader's lowest line at the end
  double lost_mass = 0.0;            // fell off the substrate's end or left the domain
  long particles = 0;
};

// The top surface over the sampling region from particles gathered on rank 0.
std::vector<double> profile(const SpreadingSetup& s, const dem::GatheredParticles& P) {
  return dem::top_surface(s.grid, s.base, P.x, P.radius);
}

std::string map_csv(const dem::ProfileGrid& g, const std::vector<double>& h) {
  std::ostringstream o;
  o.precision(9);
  o << "# x [m], y [m], z [m]: top surface read by the profilometer (pstac spreading)\n"
       "x,y,z\n";
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      o << g.x(i) << ',' << g.y(j) << ',' << h[static_cast<std::size_t>(j) * g.nx + i] << '\n';
  return o.str();
}

std::string particles_csv(const dem::GatheredParticles& P) {
  std::ostringstream o;
  o.precision(9);
  o << "# particles at the end of the pass (pstac spreading)\nx,y,z,radius,speed\n";
  for (std::size_t i = 0; i < P.size(); ++i)
    o << P.x[i].x << ',' << P.x[i].y << ',' << P.x[i].z << ',' << P.radius[i] << ',' << norm(P.v[i])
      << '\n';
  return o.str();
}

struct Outcome {
  Layer layer;
  double wall_seconds = 0.0;
};

Outcome run_spreading(const config::Config& cfg, const RunContext& ctx) {
  SpreadingSetup s = build_spreading(cfg, ctx.comm);
  io::RunDirectory dir(cfg.string("output", "dir"), ctx.comm);
  io::Summary summary;
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  const bool root = rank == 0, chatty = root && !ctx.quiet && !ctx.nested;
  if (chatty) {
    std::printf("pstac: spreading: %s at %.4g mm/s, omega %.4g rad/s (thesis sign), gap %.4g um; "
                "pass from x = %.4g to %.4g mm during t = %.4g..%.4g s\n",
                cfg.string("spreading", "spreader").c_str(), s.speed * 1e3, s.omega,
                cfg.real("spreading", "gap") * 1e6, s.x_start * 1e3, s.x_end * 1e3, s.start_time,
                s.pass_end);
    std::printf("pstac: substrate: %s, Sq measured %.4g um (target %.4g um), %d triangles\n",
                cfg.string("spreading", "substrate").c_str(), s.sq_measured * 1e6,
                s.sq_target * 1e6, s.substrate->mesh().num_triangles());
  }
  Layer layer;
  bool have_before = false;
  // The profile before the pass, at the first time-series sample once the pass starts.
  const auto before = [&](const RunState& state) {
    if (have_before || state.solver().time + 1e-12 < s.start_time) return false;
    const dem::GatheredParticles P = dem::gather_store(state.owned(), ctx.comm, 0);
    if (root) layer.before = profile(s, P);
    have_before = true;
    return false;
  };
  const DemRunResult run = run_dem(cfg, ctx, s.dem, dir, summary, {}, before);

  const dem::GatheredParticles P = dem::gather_owned(*s.dem.solver, 0);
  if (root) {
    layer.after = profile(s, P);
    std::vector<double> mass = P.mass;
    layer.m = dem::layer_metrics(s.grid, s.base, layer.after, P.x, P.radius, mass, s.speed);
    const double front = s.x_end; // ahead of the spreader's lowest line
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.x[i].x >= front) layer.heap_mass += P.mass[i];
      if (P.x[i].z < s.surface_z - 0.01) layer.lost_mass += P.mass[i];
    }
    layer.particles = static_cast<long>(P.size());
    if (layer.before.empty()) layer.before = s.base;
  }
  double v[10] = {layer.m.b_avg,      layer.m.h_avg,
                  layer.m.thk_avg,    layer.m.mass,
                  layer.m.throughput, layer.m.roughness,
                  layer.m.porosity,   layer.m.coverage,
                  layer.heap_mass,    static_cast<double>(layer.m.particles)};
  MPI_Bcast(v, 10, MPI_DOUBLE, 0, ctx.comm);
  layer.m.b_avg = v[0];
  layer.m.h_avg = v[1];
  layer.m.thk_avg = v[2];
  layer.m.mass = v[3];
  layer.m.throughput = v[4];
  layer.m.roughness = v[5];
  layer.m.porosity = v[6];
  layer.m.coverage = v[7];
  layer.heap_mass = v[8];
  layer.m.particles = static_cast<long>(v[9]);

  summary.set("spreading.spreader", cfg.string("spreading", "spreader"));
  summary.set("spreading.speed_m_per_s", s.speed);
  summary.set("spreading.omega_rad_per_s", s.omega);
  summary.set("spreading.gap_m", cfg.real("spreading", "gap"));
  summary.set("spreading.pass_start_s", s.start_time);
  summary.set("spreading.pass_end_s", s.pass_end);
  summary.set("substrate.kind", cfg.string("spreading", "substrate"));
  summary.set("substrate.sq_target_m", s.sq_target);
  summary.set("substrate.sq_measured_m", s.sq_measured);
  summary.set("layer.sample_region_m",
              std::vector<double>{s.grid.x0, s.grid.x0 + s.grid.nx * s.grid.dx, s.grid.y0,
                                  s.grid.y0 + s.grid.ny * s.grid.dy});
  summary.set("layer.profile_points", std::vector<int>{s.grid.nx, s.grid.ny});
  summary.set("layer.b_avg_m", layer.m.b_avg);
  summary.set("layer.h_avg_m", layer.m.h_avg);
  summary.set("layer.thk_avg_m", layer.m.thk_avg);
  summary.set("layer.mass_kg", layer.m.mass);
  summary.set("layer.particles", layer.m.particles);
  summary.set("layer.throughput_m2_per_s", layer.m.throughput);
  summary.set("layer.roughness_m", layer.m.roughness);
  summary.set("layer.porosity", layer.m.porosity);
  summary.set("layer.coverage", layer.m.coverage);
  summary.set("heap.mass_in_front_kg", layer.heap_mass);
  summary.set("heap.mass_lost_kg", layer.lost_mass);
  if (root) {
    io::write_text_atomic(dir.root() / "heightmap_before.csv", map_csv(s.grid, layer.before));
    io::write_text_atomic(dir.root() / "heightmap_after.csv", map_csv(s.grid, layer.after));
    io::write_text_atomic(dir.root() / "layer_particles.csv", particles_csv(P));
    summary.write(dir.summary_json());
    if (!ctx.nested) {
      std::printf("pstac: layer: thk_avg %.4g um, Ms %.4g mg (%ld particles), Qs %.4g mm2/s, "
                  "Rq %.4g um, porosity %.1f %%, coverage %.1f %%\n",
                  layer.m.thk_avg * 1e6, layer.m.mass * 1e6, layer.m.particles,
                  layer.m.throughput * 1e6, layer.m.roughness * 1e6, layer.m.porosity * 100,
                  layer.m.coverage * 100);
      std::printf("pstac: heap left in front of the spreader: %.4g mg\n", layer.heap_mass * 1e6);
      std::printf("pstac: results in %s (plot: scripts/plot_spreading.py %s)\n", dir.root().c_str(),
                  dir.root().c_str());
    }
  }
  return {layer, run.wall_seconds};
}

} // namespace

const config::Schema& spreading_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

int spreading_run(const config::Config& cfg, const RunContext& ctx) {
  run_spreading(cfg, ctx);
  return 0;
}

int spreading_check(const config::Config& cfg, const RunContext& ctx) {
  SpreadingSetup s = build_spreading(cfg, ctx.comm);
  int rank = 0;
  MPI_Comm_rank(ctx.comm, &rank);
  if (rank == 0) {
    const double dt = s.dem.solver->settings().dt;
    std::printf("pstac: check: dt = %.4g s (%.3g of the collision time %.4g s), %.0f steps to "
                "t = %.4g s; pass t = %.4g..%.4g s; substrate Sq %.4g um; sampling region "
                "%d x %d points; nothing written\n",
                dt, dt / s.dem.collision_time, s.dem.collision_time,
                std::ceil(s.dem.duration / dt - 1e-9), s.dem.duration, s.start_time, s.pass_end,
                s.sq_measured * 1e6, s.grid.nx, s.grid.ny);
  }
  return 0;
}

const std::vector<OutputSpec>& spreading_outputs() {
  static const std::vector<OutputSpec> list = {
      {"layer_mass", config::Dim::Mass, "Ms: powder mass in the sampling region"},
      {"layer_thickness", config::Dim::Length, "thk_avg: mean layer thickness"},
      {"layer_throughput", config::Dim::None, "Qs = U thk_avg, m2/s (volume per time and width)"},
      {"layer_roughness", config::Dim::Length, "Rq of the top surface"},
      {"layer_porosity", config::Dim::None, "porosity of the layer, a fraction"},
      {"layer_coverage", config::Dim::None, "fraction of the region covered by powder"},
      {"heap_mass", config::Dim::Mass, "powder left in front of the spreader"},
  };
  return list;
}

Outputs spreading_measure(const config::Config& cfg, const RunContext& ctx) {
  const Outcome o = run_spreading(cfg, ctx);
  return {{"layer_mass", o.layer.m.mass},
          {"layer_thickness", o.layer.m.thk_avg},
          {"layer_throughput", o.layer.m.throughput},
          {"layer_roughness", o.layer.m.roughness},
          {"layer_porosity", o.layer.m.porosity},
          {"layer_coverage", o.layer.m.coverage},
          {"heap_mass", o.layer.heap_mass}};
}

} // namespace pstac::scenarios
