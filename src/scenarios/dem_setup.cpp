#include "scenarios/dem_setup.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "dem/materials.hpp"
#include "dem/sphere.hpp"
#include "dem/timestep.hpp"
#include "io/collective_error.hpp"
#include "mesh/mesh_setup.hpp"
#include "scenarios/dem_setup_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <limits>

namespace pstac::scenarios {

using config::Dim;
using config::KeySpec;
using config::Type;

using config::choice;
using config::key;
using config::required;

namespace {

KeySpec sieve_file_key() {
  return config::existing_file(
      "sieve_file",
      "sieve: CSV of diameter and cumulative mass fraction passing, relative to the config file.");
}

} // namespace

void make_duration_optional(config::Schema& schema, const std::string& help) {
  for (auto& k : schema.section("simulation").keys)
    if (k.name == "duration") {
      k.required = false;
      k.default_value = "0";
      k.help = help;
    }
}

void add_dem_schema(config::Schema& schema) {
  auto& sim = schema.section("simulation");
  sim.help = "Time integration and neighbour search.";
  sim.required = true;
  sim.keys = {
      required(key("duration", Type::Real, Dim::Time, "", "Simulated time to run.", 0.0)),
      key("timestep", Type::Real, Dim::Time, "0",
          "Time step; 0 takes timestep_fraction of the collision time of the stiffest, "
          "lightest pair.",
          0.0),
      key("timestep_fraction", Type::Real, Dim::None, "0.02",
          "Fraction of the shortest collision time used as time step (1/50 by default; above "
          "0.1 a warning, above 0.25 refused as unstable).",
          1e-6, 0.25),
      key("gravity", Type::Vec3, Dim::Acceleration, "0, 0, -9.81",
          "Gravitational acceleration (each component within 1000 g).", -1e4, 1e4),
      key("rotation", Type::Bool, Dim::None, "off",
          "Integrate particle rotation. off = translation only, the thesis model (its 'rolling "
          "and twisting ignored'); with a pure slider and rotation on, spheres roll away."),
      key("skin", Type::Real, Dim::None, "0.2",
          "Verlet skin as a fraction of the largest particle diameter.", 0.0, 10.0),
      choice("neighbor_rebuild", {"displacement", "interval"}, "displacement",
             "Rebuild neighbour lists when a particle moved half the skin, or every "
             "neighbor_interval steps (as the thesis does)."),
      key("neighbor_interval", Type::Integer, Dim::None, "100",
          "Steps between rebuilds in interval mode.", 1, 1e9),
      key("seed", Type::Integer, Dim::None, "1", "Seed of every random number stream.", 0, 1e18),
      choice("backend", {"auto", "cpu", "cuda", "cuda-decomposed"}, "auto",
             "Where the particles are stepped. auto: on a GPU when one is visible and the run "
             "allows it (no force-controlled mesh motion, no pour onto a mesh with tangential "
             "history; a pour's insertion steps run on the host), else "
             "on the CPU; cuda: on a GPU or an error saying why not (one GPU per rank: local "
             "rank modulo the visible devices; on several ranks each steps its subdomain, "
             "rebuilds on the host); cuda-decomposed: that multi-rank path on one rank too; "
             "cpu: on the CPU."),
  };

  auto& dom = schema.section("domain");
  dom.help = "Simulation box; particles leaving it through a non-periodic side are removed.";
  dom.required = true;
  dom.keys = {
      required(key("lo", Type::Vec3, Dim::Length, "", "Lower corner.")),
      required(key("hi", Type::Vec3, Dim::Length, "", "Upper corner.")),
      key("periodic", Type::String, Dim::None, "none",
          "Periodic axes: none, or any of x, y, z (for example xy)."),
  };

  dem::add_material_schema(schema);

  auto& wall = schema.section("wall");
  wall.family = true;
  wall.help = "Analytic walls: [wall.NAME] with a plane or a cylinder.";
  wall.keys = {
      choice("type", {"plane", "cylinder_inside", "cylinder_outside"}, "plane",
             "plane; cylinder_inside keeps particles inside (a vessel); cylinder_outside keeps "
             "them outside (a shaft)."),
      key("point", Type::Vec3, Dim::Length, "0, 0, 0", "A point on the plane or the axis."),
      key("normal", Type::Vec3, Dim::None, "0, 0, 1",
          "Plane: normal pointing to the particle side. Cylinder: axis direction."),
      key("radius", Type::Real, Dim::Length, "0", "Cylinder radius.", 0.0),
      required(key("material", Type::String, Dim::None, "", "Material of the wall.")),
      key("velocity", Type::Vec3, Dim::Velocity, "0, 0, 0", "Translation velocity."),
      key("omega", Type::Real, Dim::AngularVelocity, "0", "Spin about the axis (cylinders)."),
  };

  add_bond_schema(schema);

  auto& ins = schema.section("insert");
  ins.family = true;
  ins.help = "Particle insertion: [insert.NAME] fills a region by lattice, random packing or "
             "pouring.";
  ins.keys = {
      choice("mode", {"lattice", "random", "pour"}, "pour",
             "lattice: hexagonal close packing; random: non-overlapping random packing; pour: "
             "random insertion at a rate."),
      choice("region", {"box", "cylinder"}, "box", "Shape of the insertion region."),
      key("lo", Type::Vec3, Dim::Length, "0, 0, 0", "Box: lower corner."),
      key("hi", Type::Vec3, Dim::Length, "0, 0, 0", "Box: upper corner."),
      key("base", Type::Vec3, Dim::Length, "0, 0, 0", "Cylinder: centre of the bottom face."),
      key("radius", Type::Real, Dim::Length, "0", "Cylinder radius.", 0.0),
      key("height", Type::Real, Dim::Length, "0", "Cylinder height (along +z).", 0.0),
      required(key("material", Type::String, Dim::None, "", "Material of the particles.")),
      choice("distribution", {"mono", "normal", "lognormal", "sieve"}, "mono",
             "Size distribution of the diameters."),
      key("diameter", Type::Real, Dim::Length, "0", "mono: the diameter.", 0.0),
      key("d_mean", Type::Real, Dim::Length, "0", "normal: mean diameter.", 0.0),
      key("d_std", Type::Real, Dim::Length, "0", "normal: standard deviation.", 0.0),
      key("d_median", Type::Real, Dim::Length, "0", "lognormal: median diameter.", 0.0),
      key("geo_std", Type::Real, Dim::None, "1", "lognormal: geometric standard deviation.", 1.0),
      key("d_min", Type::Real, Dim::Length, "0", "normal/lognormal: smallest diameter kept.", 0.0),
      key("d_max", Type::Real, Dim::Length, "0", "normal/lognormal: largest diameter kept.", 0.0),
      sieve_file_key(),
      key("count", Type::Integer, Dim::None, "0",
          "How many particles (lattice: at most this many, 0 fills the region).", 0,
          kMaxInsertedParticles),
      key("fraction", Type::Real, Dim::None, "0",
          "random: solid fraction to reach (0 = use count).", 0.0, 0.74),
      key("rate", Type::Real, Dim::Frequency, "0", "pour: particles per second.", 0.0),
      key("interval", Type::Real, Dim::Time, "10ms",
          "pour: time between insertion batches (each batch rebuilds the neighbour lists).", 0.0),
      key("start", Type::Real, Dim::Time, "0", "Time of the first insertion.", 0.0),
      key("gap", Type::Real, Dim::None, "0",
          "lattice: extra spacing as a fraction of the largest diameter.", 0.0, 10.0),
      key("velocity", Type::Vec3, Dim::Velocity, "0, 0, 0", "Initial velocity."),
      key("fixed", Type::Bool, Dim::None, "off", "Inserted particles never move."),
  };

  mesh::add_mesh_schema(schema);

  auto& out = schema.section("output");
  out.help = "Where and how often results are written.";
  out.keys = {
      key("dir", Type::String, Dim::None, "results",
          "Run directory, relative to the working directory (created)."),
      key("snapshot_interval", Type::Real, Dim::Time, "0",
          "Simulated time between HDF5/XDMF snapshots (0: first and last only).", 0.0),
      key("timeseries_interval", Type::Real, Dim::Time, "0",
          "Simulated time between time-series rows (0: 200 rows per run).", 0.0),
      key("progress_interval", Type::Real, Dim::Time, "5s",
          "Wall-clock time between progress lines.", 0.0),
      key("checkpoint_interval", Type::Real, Dim::Time, "0",
          "Simulated time between checkpoints (checkpoint.h5, replaced each time; 0: one at "
          "the end only). Restart from one with [restart] from.",
          0.0),
  };

  auto& par = schema.section("parallel");
  par.help = "Domain decomposition over MPI ranks (see docs/parallel.md).";
  par.keys = {
      key("balance_threshold", Type::Real, Dim::None, "1.2",
          "Re-partition the blocks when the busiest rank has this many times the mean work "
          "(0: never re-partition).",
          0.0, 1e9),
      key("balance_every", Type::Integer, Dim::None, "10",
          "At most one re-partition per this many neighbour-list rebuilds.", 1, 1e9),
  };

  auto& rs = schema.section("restart");
  rs.help = "Continue a run from a checkpoint written by the same configuration.";
  rs.keys = {
      key("from", Type::String, Dim::None, "",
          "checkpoint.h5 to continue from (empty: start at t = 0). [simulation] duration is "
          "the total simulated time, counted from the original start; any rank count."),
  };
}

namespace {

dem::Wall build_wall(const config::Config& cfg, const std::string& name,
                     const dem::MaterialTable& mats) {
  const std::string s = "wall." + name;
  dem::Wall w;
  const std::string& type = cfg.string(s, "type");
  w.type = type == "plane"             ? dem::WallType::Plane
           : type == "cylinder_inside" ? dem::WallType::CylinderInside
                                       : dem::WallType::CylinderOutside;
  w.point = cfg.vec3(s, "point");
  const Vec3 n = cfg.vec3(s, "normal");
  if (norm(n) == 0.0) {
    const auto& v = cfg.value(s, "normal");
    throw InputError(v.where.file + ":" + std::to_string(v.where.line) + ": [" + s +
                     "] normal must not be zero");
  }
  w.axis = n / norm(n);
  w.radius = cfg.real(s, "radius");
  if (w.type != dem::WallType::Plane && w.radius <= 0.0) {
    throw InputError(cfg.source_file() + ": [" + s + "] a cylinder needs radius > 0");
  }
  w.material = mats.index(cfg.string(s, "material"), "[" + s + "] material");
  w.velocity = cfg.vec3(s, "velocity");
  w.omega = cfg.real(s, "omega");
  return w;
}

dem::SizeDistribution build_sizes(const config::Config& cfg, const std::string& s) {
  const std::string& kind = cfg.string(s, "distribution");
  auto positive = [&](const char* k) {
    const double v = cfg.real(s, k);
    if (v <= 0.0)
      throw InputError(cfg.source_file() + ": [" + s + "] distribution = " + kind + " needs " + k +
                       " > 0");
    return v;
  };
  if (kind == "mono") return dem::SizeDistribution::mono(positive("diameter"));
  if (kind == "normal")
    return dem::SizeDistribution::normal(positive("d_mean"), cfg.real(s, "d_std"),
                                         positive("d_min"), positive("d_max"));
  if (kind == "lognormal")
    return dem::SizeDistribution::lognormal(positive("d_median"), cfg.real(s, "geo_std"),
                                            positive("d_min"), positive("d_max"));
  if (cfg.string(s, "sieve_file").empty())
    throw InputError(cfg.source_file() + ": [" + s + "] distribution = sieve needs sieve_file");
  return dem::SizeDistribution::sieve_file(cfg.string(s, "sieve_file"));
}

dem::InsertSpec build_insert(const config::Config& cfg, const std::string& name,
                             const dem::MaterialTable& mats, std::uint64_t seed) {
  const std::string s = "insert." + name;
  dem::InsertSpec spec;
  spec.name = name;
  const std::string& mode = cfg.string(s, "mode");
  spec.mode = mode == "lattice"  ? dem::InsertSpec::Mode::Lattice
              : mode == "random" ? dem::InsertSpec::Mode::Random
                                 : dem::InsertSpec::Mode::Pour;
  if (cfg.string(s, "region") == "box") {
    const Vec3 lo = cfg.vec3(s, "lo"), hi = cfg.vec3(s, "hi");
    if (!(hi.x > lo.x && hi.y > lo.y && hi.z > lo.z))
      throw InputError(cfg.source_file() + ": [" + s + "] region box needs hi > lo on each axis");
    spec.region = dem::Region::box(lo, hi);
  } else {
    if (cfg.real(s, "radius") <= 0.0 || cfg.real(s, "height") <= 0.0)
      throw InputError(cfg.source_file() + ": [" + s +
                       "] region cylinder needs radius > 0 and height > 0");
    spec.region =
        dem::Region::cylinder(cfg.vec3(s, "base"), cfg.real(s, "radius"), cfg.real(s, "height"));
  }
  spec.sizes = build_sizes(cfg, s);
  spec.material = mats.index(cfg.string(s, "material"), "[" + s + "] material");
  spec.density = mats.materials[spec.material].density;
  spec.count = cfg.integer(s, "count");
  spec.fraction = cfg.real(s, "fraction");
  spec.rate = cfg.real(s, "rate");
  spec.interval = cfg.real(s, "interval");
  spec.start = cfg.real(s, "start");
  spec.gap = cfg.real(s, "gap");
  spec.velocity = cfg.vec3(s, "velocity");
  spec.flags = cfg.boolean(s, "fixed") ? dem::kFixed : 0u;
  spec.seed = seed;
  if (spec.mode == dem::InsertSpec::Mode::Pour && (spec.count <= 0 || spec.rate <= 0.0))
    throw InputError(cfg.source_file() + ": [" + s + "] mode = pour needs count > 0 and rate > 0");
  if (spec.mode == dem::InsertSpec::Mode::Random && spec.count <= 0 && spec.fraction <= 0.0)
    throw InputError(cfg.source_file() + ": [" + s +
                     "] mode = random needs count > 0 or fraction > 0");
  return spec;
}

dem::Domain build_domain(const config::Config& cfg) {
  dem::Domain d;
  d.lo = cfg.vec3("domain", "lo");
  d.hi = cfg.vec3("domain", "hi");
  if (!(d.hi.x > d.lo.x && d.hi.y > d.lo.y && d.hi.z > d.lo.z))
    throw InputError(cfg.source_file() + ": [domain] hi must exceed lo on every axis");
  const std::string& per = cfg.string("domain", "periodic");
  if (per != "none")
    for (char c : per) {
      if (c < 'x' || c > 'z')
        throw InputError(cfg.source_file() + ": [domain] periodic = '" + per +
                         "': expected none or letters from xyz");
      d.periodic[c - 'x'] = true;
    }
  return d;
}

// Shortest collision time over the material pairs that can meet, for the smallest and the
// largest particles each insertion can make (stiffest and lightest pairs).
double shortest_collision_time(const std::vector<dem::InsertSpec>& specs,
                               const std::vector<dem::Wall>& walls,
                               const std::vector<int>& mesh_materials,
                               const dem::MaterialTable& mats) {
  struct Kind {
    int material;
    double radius, mass;
  };
  std::vector<Kind> kinds;
  for (const auto& s : specs)
    for (double d : {s.sizes.min_diameter(), s.sizes.max_diameter()}) {
      const double r = 0.5 * d;
      kinds.push_back({s.material, r, dem::sphere_mass(s.density, r)});
    }
  double tc = std::numeric_limits<double>::infinity();
  for (const auto& a : kinds) {
    for (const auto& b : kinds) {
      const auto& p = mats.pair(a.material, b.material);
      if (p.defined) tc = std::min(tc, dem::collision_time(p, a.radius, a.mass, b.radius, b.mass));
    }
    for (const auto& w : walls) {
      const auto& p = mats.pair(a.material, w.material);
      if (p.defined) tc = std::min(tc, dem::collision_time(p, a.radius, a.mass, 0.0, 0.0));
    }
    for (const int m : mesh_materials) { // a mesh is a wall of infinite mass and radius
      const auto& p = mats.pair(a.material, m);
      if (p.defined) tc = std::min(tc, dem::collision_time(p, a.radius, a.mass, 0.0, 0.0));
    }
  }
  return tc;
}

// Velocity Verlet on a linear contact is unstable above dt = 2/omega = 0.64 of the collision
// time, and particles fly off well below it (0.63 lost 8 of 10); above a quarter the contact is
// resolved by fewer than four steps. Refused above kMaxStepFraction, a warning above
// kSafeStepFraction, and a step count that cannot be counted is refused too.
constexpr double kMaxStepFraction = 0.25;
constexpr double kSafeStepFraction = 0.1;
constexpr double kMaxSteps = 1e15;

void check_time_step(const config::Config& cfg, double dt, double collision_time, double duration,
                     MPI_Comm comm) {
  const std::string step_at = cfg.where(
      "simulation", cfg.real("simulation", "timestep") > 0.0 ? "timestep" : "timestep_fraction");
  const double fraction = dt / collision_time;
  if (std::isfinite(collision_time) && fraction > kMaxStepFraction)
    throw InputError(fmt::format("{}: the time step {:.4g} s is {:.3g} of the collision time "
                                 "{:.4g} s; above {} a contact takes fewer than {} steps and the "
                                 "integration is unstable (particles are lost): lower it",
                                 step_at, dt, fraction, collision_time, kMaxStepFraction,
                                 static_cast<int>(1.0 / kMaxStepFraction)));
  if (!(duration / dt < kMaxSteps))
    throw InputError(fmt::format("{}: {:.4g} s at a time step of {:.4g} s is {:.3g} steps, more "
                                 "than a run can count ({:.0e})",
                                 cfg.where("simulation", "duration"), duration, dt, duration / dt,
                                 kMaxSteps));
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0 && std::isfinite(collision_time) && fraction > kSafeStepFraction)
    std::fprintf(stderr,
                 "pstac: warning: %s: the time step is %.3g of the collision time (above %.2g a "
                 "contact takes fewer than %d steps; results may depend on it)\n",
                 step_at.c_str(), fraction, kSafeStepFraction,
                 static_cast<int>(1.0 / kSafeStepFraction));
}

DemSetup build_dem_here(const config::Config& cfg, MPI_Comm comm,
                        const std::vector<std::string>& body_materials, bool particles_optional) {
  dem::MaterialTable mats = dem::build_material_table(cfg);
  std::vector<dem::Wall> walls;
  for (const auto& name : cfg.instances("wall")) walls.push_back(build_wall(cfg, name, mats));
  const auto seed = static_cast<std::uint64_t>(cfg.integer("simulation", "seed"));
  std::vector<dem::InsertSpec> specs;
  std::uint64_t k = 0;
  for (const auto& name : cfg.instances("insert"))
    specs.push_back(build_insert(cfg, name, mats, seed * 1000003ULL + (++k)));
  if (specs.empty() && !particles_optional)
    throw InputError(cfg.source_file() + ": no [insert.NAME] section: nothing to simulate");
  const dem::Domain domain = build_domain(cfg);
  for (const auto& spec : specs) check_insert_fits(cfg, spec, domain, walls);

  DemSetup out;
  out.duration = cfg.real("simulation", "duration");
  out.backend = cfg.string("simulation", "backend");
  std::vector<int> mesh_mats = mesh::mesh_materials(cfg, mats);
  for (const auto& m : body_materials) mesh_mats.push_back(mats.index(m, "body material"));
  check_contact_pairs(cfg, specs, walls, mesh_mats, mats);
  out.collision_time = shortest_collision_time(specs, walls, mesh_mats, mats);
  dem::SolverSettings st;
  st.dt = cfg.real("simulation", "timestep");
  if (st.dt <= 0.0) st.dt = cfg.real("simulation", "timestep_fraction") * out.collision_time;
  if (!(st.dt > 0.0 && std::isfinite(st.dt)))
    throw InputError(cfg.source_file() +
                     ": cannot derive a time step (no contact pair defined "
                     "for the inserted materials?); give [simulation] timestep");
  check_time_step(cfg, st.dt, out.collision_time, out.duration, comm);
  st.gravity = cfg.vec3("simulation", "gravity");
  st.rotation = cfg.boolean("simulation", "rotation");
  double dmax = 0.0;
  for (const auto& s : specs) dmax = std::max(dmax, s.sizes.max_diameter());
  st.skin = cfg.real("simulation", "skin") * dmax;
  st.rebuild = cfg.string("simulation", "neighbor_rebuild") == "interval"
                   ? dem::NeighborList::Mode::Interval
                   : dem::NeighborList::Mode::Displacement;
  st.rebuild_interval = cfg.integer("simulation", "neighbor_interval");
  st.balance_threshold = cfg.real("parallel", "balance_threshold");
  st.balance_every = cfg.integer("parallel", "balance_every");

  out.solver = std::make_unique<dem::Solver>(comm, domain, std::move(mats), std::move(walls), st);
  for (auto& s : specs) out.solver->add_inserter(std::move(s));
  mesh::build_mesh_bodies(cfg, *out.solver);
  out.bonds = build_bonds(cfg, *out.solver, out.backend);
  return out;
}

} // namespace

// The set-up depends only on the config and the files it names, so every rank fails alike;
// the agreement makes sure of it before the error is printed once.
DemSetup build_dem(const config::Config& cfg, MPI_Comm comm,
                   const std::vector<std::string>& body_materials, bool particles_optional) {
  DemSetup out;
  io::agree_on_input(comm,
                     [&] { out = build_dem_here(cfg, comm, body_materials, particles_optional); });
  return out;
}

} // namespace pstac::scenarios
