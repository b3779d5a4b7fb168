#include "scenarios/bond_setup.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <limits>
#include <memory>

namespace pstac::scenarios {

using config::Dim;
using config::Type;

void add_bond_schema(config::Schema& schema) {
  auto& b = schema.section("bonds");
  b.help = "Bonded-particle model (thesis eqs. 10.1-10.6): at `time` every grain is bonded to "
           "the grains within distance_ratio (r_i + r_j) of it; bonds carry normal and shear "
           "springs of K_bond = stiffness_factor Kn and break for good at their strength "
           "strength_factor K_bond Delta_max (phi / d0).";
  b.keys = {
      config::key("enabled", Type::Bool, Dim::None, "false", "Bond the grains."),
      config::key("time", Type::Real, Dim::Time, "0",
                  "When to bond (the end of the first step reaching it), e.g. once settled.", 0.0),
      config::key("distance_ratio", Type::Real, Dim::None, "1.1",
                  "Bonding reach: centre distance over r_i + r_j (>= 1, at most 1 + [simulation] "
                  "skin).",
                  1.0, 10.0),
      config::key("stiffness_factor", Type::Real, Dim::None, "0.8",
                  "gamma of eq. 10.1 (table 10.1: 0.8).", 1e-9, 1e6),
      config::key("strength_factor", Type::Real, Dim::None, "20",
                  "lambda of eq. 10.4 (table 10.1: 20).", 0.0, 1e9),
      config::key("damping_ratio", Type::Real, Dim::None, "0",
                  "Dashpot on the bond's normal and shear rates (0: undamped, the thesis).", 0.0,
                  10.0),
      config::choice("model", {"thesis", "parallel"}, "thesis",
                     "thesis: eqs. 10.1-10.6 (stiffness_factor, strength_factor); parallel: "
                     "Potyondy & Cundall's (2004) parallel bond with bending and twisting "
                     "moments (radius_factor, modulus, stiffness_ratio, tensile_strength, "
                     "shear_strength; needs [simulation] rotation = on)."),
      config::key("radius_factor", Type::Real, Dim::None, "1",
                  "parallel: bond radius over the smaller grain's radius.", 1e-3, 10.0),
      config::key("modulus", Type::Real, Dim::Pressure, "0",
                  "parallel: bond modulus E_c; normal stiffness per area E_c / (r_i + r_j).", 0.0,
                  1e15),
      config::key("stiffness_ratio", Type::Real, Dim::None, "2.5",
                  "parallel: normal over shear stiffness.", 1e-3, 1e3),
      config::key("tensile_strength", Type::Real, Dim::Pressure, "0",
                  "parallel: the bond breaks when its peak tensile stress reaches this.", 0.0,
                  1e15),
      config::key("shear_strength", Type::Real, Dim::Pressure, "0",
                  "parallel: ... or its peak shear stress this.", 0.0, 1e15),
  };
}

namespace {

// The smallest grain the inserters make: the stiffest, lightest bond is between two of them.
std::pair<double, double> smallest_grain(const dem::Solver& solver) {
  double r = std::numeric_limits<double>::infinity(), rho = 0.0;
  for (const auto& ins : solver.inserters())
    if (0.5 * ins.spec().sizes.min_diameter() < r) {
      r = 0.5 * ins.spec().sizes.min_diameter();
      rho = ins.spec().density;
    }
  return {r, rho};
}

dem::ParallelBondParams parallel_params(const config::Config& cfg, const dem::Solver& solver) {
  dem::ParallelBondParams pb;
  pb.radius_factor = cfg.real("bonds", "radius_factor");
  pb.modulus = cfg.real("bonds", "modulus");
  pb.stiffness_ratio = cfg.real("bonds", "stiffness_ratio");
  pb.tensile_strength = cfg.real("bonds", "tensile_strength");
  pb.shear_strength = cfg.real("bonds", "shear_strength");
  for (const char* k : {"modulus", "tensile_strength", "shear_strength"})
    if (!(cfg.real("bonds", k) > 0.0))
      throw InputError(cfg.where("bonds", k) + ": model = parallel needs it > 0");
  if (!solver.settings().rotation)
    throw InputError(cfg.where("simulation", "rotation") +
                     ": the parallel bond's moments turn the grains: set rotation = on");
  // The bond is a spring beside the contact's: its period must be resolved by the step too.
  const auto [r, rho] = smallest_grain(solver);
  if (std::isfinite(r) && rho > 0.0) {
    const double m = rho * 4.0 / 3.0 * dem::kPi * r * r * r;
    const double t_bond = dem::kPi * std::sqrt(0.5 * m / dem::parallel_bond_stiffness(pb, r, r));
    const double dt = solver.settings().dt;
    const double most =
        cfg.user_set("simulation", "timestep") ? 0.1 : cfg.real("simulation", "timestep_fraction");
    if (dt > most * t_bond + 1e-30)
      throw InputError(fmt::format("{}: the parallel bonds between the smallest grains vibrate "
                                   "with a half period of {:.4g} s; the time step {:.4g} s is "
                                   "{:.3g} of it, above timestep_fraction {:.3g}: give "
                                   "[simulation] timestep = {:.3g} s or a smaller modulus",
                                   cfg.where("bonds", "modulus"), t_bond, dt, dt / t_bond, most,
                                   most * t_bond));
  }
  return pb;
}

} // namespace

BondSchedule build_bonds(const config::Config& cfg, dem::Solver& solver, std::string& backend) {
  BondSchedule s;
  if (!cfg.boolean("bonds", "enabled")) return s;
  // The device keeps bonds on one rank only (the decomposed GPU path has none yet).
  int nranks = 1;
  MPI_Comm_size(solver.comm(), &nranks);
  if (backend == "cuda-decomposed" || (backend == "cuda" && nranks > 1))
    throw InputError(cfg.where("simulation", "backend") +
                     ": [bonds] run on the GPU on one rank only so far (the decomposed GPU path "
                     "has no bonds): backend = cpu, or cuda on one rank");
  s.time = cfg.real("bonds", "time");
  s.distance_ratio = cfg.real("bonds", "distance_ratio");
  // Bond partners must be in the neighbour reach, which is what the ghost layer holds.
  const double skin_fraction = cfg.real("simulation", "skin");
  if (s.distance_ratio > 1.0 + skin_fraction)
    throw InputError(fmt::format("{}: {} reaches beyond the neighbour cut-off (1 + [simulation] "
                                 "skin = {}): raise the skin or lower the ratio",
                                 cfg.where("bonds", "distance_ratio"), s.distance_ratio,
                                 1.0 + skin_fraction));
  dem::BondParams p;
  p.stiffness_factor = cfg.real("bonds", "stiffness_factor");
  p.strength_factor = cfg.real("bonds", "strength_factor");
  p.damping_ratio = cfg.real("bonds", "damping_ratio");
  std::unique_ptr<dem::BondSet> set;
  if (cfg.string("bonds", "model") == "parallel") {
    const dem::ParallelBondParams pb = parallel_params(cfg, solver);
    set = std::make_unique<dem::BondSet>(solver.domain(), solver.materials(), p, pb);
  } else {
    set = std::make_unique<dem::BondSet>(solver.domain(), solver.materials(), p);
  }
  s.set = set.get();
  solver.add_contributor(std::move(set));
  s.pending = true;
  return s;
}

namespace {

// Whether a step ending at time t (step dt) reaches the bonding time.
bool reaches_bonding(const BondSchedule& s, double t, double dt) {
  return t + 0.5 * dt >= s.time;
}

} // namespace

void bond_if_due(BondSchedule& s, dem::Solver& solver, bool print) {
  if (!s.pending) return;
  const double dt = solver.settings().dt;
  if (!reaches_bonding(s, solver.time, dt)) return;
  s.pending = false;
  // A restart past the bonding time: the checkpoint brought the bonds.
  if (solver.time - dt > s.time + 0.5 * dt) return;
  s.set->bond(solver.particles, s.distance_ratio);
  s.set->reduce(solver.comm());
  if (print)
    std::printf("pstac: bonded %ld pairs of grains at t = %.6g s\n", s.set->counts().intact,
                solver.time);
}

long steps_to_bonding(const BondSchedule& s, const dem::Solver& solver, long n) {
  if (!s.pending) return 0;
  const double dt = solver.settings().dt;
  double t = solver.time; // summed step by step, as the solver's clock
  for (long k = 1; k <= n; ++k) {
    t += dt;
    if (reaches_bonding(s, t, dt)) return k;
  }
  return 0;
}

dem::BondSet* bond_set(const dem::Solver& solver) {
  for (const auto& c : solver.contributors())
    if (auto* b = dynamic_cast<dem::BondSet*>(c.get())) return b;
  return nullptr;
}

} // namespace pstac::scenarios
