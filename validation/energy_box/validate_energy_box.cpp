// Energy conservation of an elastic, frictionless granular gas in a box (see README.md).
// Runs the real Solver (replicated-data MPI scheme) and sums kinetic plus elastic spring
// energy from the particle state; prints one PASS/FAIL line per quantity.
#include "dem/gather.hpp"
#include "dem/solver.hpp"
#include "dem/timestep.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mpi.h>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace pstac;
using namespace pstac::dem;

namespace {

constexpr double kDensity = 2500.0;
constexpr double kVmax = 0.1;          // V_max of eq. 6.1 (m/s)
constexpr double kDeltaRatio = 0.005;  // Delta_max / phi of eq. 6.1
constexpr double kTolerance = 1e-6;    // relative energy error
constexpr double kMomentumTol = 1e-12; // periodic x, y: momentum relative to sum m |v|

struct Options {
  long steps = 100000;
  double dt_fraction = 1.0 / 500.0; // dt / t_c of the smallest pair (see README.md)
  long sample = 100;                // steps between energy samples
  long particles = 1000;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    if (k == "--steps") o.steps = std::atol(argv[a + 1]);
    if (k == "--dt-fraction") o.dt_fraction = std::atof(argv[a + 1]);
    if (k == "--sample") o.sample = std::atol(argv[a + 1]);
    if (k == "--particles") o.particles = std::atol(argv[a + 1]);
  }
  return o;
}

// Kn of eq. 6.1, written out here: m_eq (V_max / (ratio phi))^2 (walls: m_eq = m, phi = 2 r).
double stiffness(double m_eq, double phi) {
  const double w = kVmax / (kDeltaRatio * phi);
  return m_eq * w * w;
}

// Elastic energy 1/2 Kn delta^2 summed over every touching pair (all pairs i < j, by brute
// force with the minimum image) and every particle-wall contact, over the particles of all
// ranks gathered onto every rank.
struct Springs {
  double energy = 0.0;
  long contacts = 0;
};

Springs spring_energy(const Solver& s) {
  const GatheredParticles p = gather_owned(s, -1);
  const Domain& d = s.domain();
  Springs out;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const double rs = p.radius[i] + p.radius[j];
      const Vec3 dx = d.displacement(p.x[i], p.x[j]);
      if (std::abs(dx.x) >= rs || std::abs(dx.y) >= rs || std::abs(dx.z) >= rs) continue;
      const double dist = norm(dx);
      if (dist >= rs) continue;
      const double m_eq = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
      const double delta = rs - dist;
      out.energy += 0.5 * stiffness(m_eq, rs) * delta * delta;
      ++out.contacts;
    }
    for (const Wall& w : s.walls()) {
      const double delta = p.radius[i] - dot(p.x[i] - w.point, w.axis);
      if (delta <= 0.0) continue;
      out.energy += 0.5 * stiffness(p.mass[i], 2.0 * p.radius[i]) * delta * delta;
      ++out.contacts;
    }
  }
  return out;
}

// Sum over owned particles of m v (x, y) and m |v|, reduced over ranks.
void momentum(const Solver& s, double out[3]) {
  double local[3] = {0, 0, 0};
  for (const std::int32_t i : s.owned_indices()) {
    local[0] += s.particles.mass[i] * s.particles.v[i].x;
    local[1] += s.particles.mass[i] * s.particles.v[i].y;
    local[2] += s.particles.mass[i] * norm(s.particles.v[i]);
  }
  MPI_Allreduce(local, out, 3, MPI_DOUBLE, MPI_SUM, s.comm());
}

double max_omega(const Solver& s) {
  double local = 0.0, global = 0.0;
  for (const std::int32_t i : s.owned_indices()) local = std::max(local, norm(s.particles.w[i]));
  MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, s.comm());
  return global;
}

int run(const Options& opt, int rank) {
  const auto t0 = std::chrono::steady_clock::now();
  // 16 x 16 mm periodic in x and y, plane walls at z = 0 and z = 14 mm.
  Domain d;
  d.lo = {0, 0, 0};
  d.hi = {16e-3, 16e-3, 14e-3};
  d.periodic[0] = d.periodic[1] = true;
  Wall bottom, top;
  bottom.point = {0, 0, 0};
  bottom.axis = {0, 0, 1};
  top.point = {0, 0, 14e-3};
  top.axis = {0, 0, -1};

  // One material; particle-particle and particle-wall: linear, e = 1 (zeta = 0), mu = 0.
  MaterialTable mats;
  mats.materials.push_back({"elastic", kDensity, 0.0, 0.3});
  PairParams pp;
  pp.normal = NormalLaw::Linear;
  pp.tangential = TangentialLaw::Slider;
  pp.restitution = 1.0;
  pp.damping_ratio = 0.0;
  pp.friction = 0.0;
  pp.v_max = kVmax;
  pp.delta_max_ratio = kDeltaRatio;
  pp.defined = true;
  mats.pairs.assign(1, pp);

  const double d_min = 0.8e-3, d_max = 1.2e-3;
  const double r_min = 0.5 * d_min;
  const double m_min = kDensity * 4.0 / 3.0 * std::numbers::pi * r_min * r_min * r_min;
  // Linear law: omega0 = V_max / (ratio phi) depends on phi only, so the smallest pair has the
  // shortest collision (shorter than a smallest sphere on a wall, phi = 2 r as well).
  const double tc = collision_time(pp, r_min, m_min, r_min, m_min);

  SolverSettings st;
  st.dt = opt.dt_fraction * tc;
  st.gravity = {0, 0, 0};
  st.rotation = true;
  st.skin = 0.1e-3;
  Solver solver(MPI_COMM_WORLD, d, mats, {bottom, top}, st);

  InsertSpec spec;
  spec.mode = InsertSpec::Mode::Random;
  spec.region = Region::box(d.lo, d.hi);
  spec.sizes = SizeDistribution::normal(1e-3, 0.1e-3, d_min, d_max);
  spec.density = kDensity;
  spec.count = opt.particles;
  spec.seed = 2024;
  solver.add_inserter(spec);
  solver.insert_due();

  // Random velocities from the global id (the same on every rank, ghosts included), zero mean
  // momentum in x, y.
  ParticleStore& P = solver.particles;
  for (std::size_t i = 0; i < P.size(); ++i) {
    std::mt19937_64 rng(7919 * P.gid[i] + 17);
    std::normal_distribution<double> g(0.0, 0.05);
    P.v[i] = {g(rng), g(rng), g(rng)};
  }
  double mom[3] = {0, 0, 0}, local_mass = 0.0, mass = 0.0;
  momentum(solver, mom);
  for (const std::int32_t i : solver.owned_indices()) local_mass += P.mass[i];
  MPI_Allreduce(&local_mass, &mass, 1, MPI_DOUBLE, MPI_SUM, solver.comm());
  for (std::size_t i = 0; i < P.size(); ++i) {
    P.v[i].x -= mom[0] / mass;
    P.v[i].y -= mom[1] / mass;
  }
  const long n0 = static_cast<long>(solver.particle_count());

  auto total_energy = [&](Springs& sp) {
    const Solver::Energies e = solver.energies();
    sp = spring_energy(solver);
    return e.translational + e.rotational + sp.energy;
  };
  Springs sp0;
  const double e0 = total_energy(sp0);
  double p0[3];
  momentum(solver, p0);

  double worst = 0.0, worst_t = 0.0, max_spring_share = 0.0, p_err = 0.0;
  long max_contacts = 0, samples = 0;
  double sum_contacts = 0.0;
  for (long k = 1; k <= opt.steps; ++k) {
    solver.step();
    if (k % opt.sample != 0 && k != opt.steps) continue;
    Springs sp;
    const double e = total_energy(sp);
    const double err = std::abs(e - e0) / e0;
    if (err > worst) worst = err, worst_t = solver.time;
    max_spring_share = std::max(max_spring_share, sp.energy / e);
    max_contacts = std::max(max_contacts, sp.contacts);
    sum_contacts += static_cast<double>(sp.contacts);
    double p[3];
    momentum(solver, p);
    p_err = std::max(p_err, std::max(std::abs(p[0] - p0[0]), std::abs(p[1] - p0[1])) / p0[2]);
    ++samples;
  }
  Springs sp_end;
  const double e_end = total_energy(sp_end);
  const long n_end = static_cast<long>(solver.particle_count());
  const double w_max = max_omega(solver);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  int nranks = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &nranks);
  bool ok = true;
  if (rank == 0) {
    std::printf("energy_box: %ld particles (%ld requested), %d ranks, %ld steps of dt = %.4g s "
                "= t_c / %.0f (t_c = %.4g s), %.4g s = %.0f t_c simulated\n",
                n0, opt.particles, nranks, opt.steps, st.dt, 1.0 / opt.dt_fraction, tc, solver.time,
                solver.time / tc);
    // Each contact lasts about t_c, so mean contacts x (run time / t_c) counts the collisions.
    const double mean_contacts = sum_contacts / std::max(1L, samples);
    std::printf("energy_box: E(0) = %.10g J, E(end) = %.10g J; %.1f contacts on average (at most "
                "%ld), about %.0f collisions in all; at most %.3g %% of the energy in springs; "
                "%ld neighbour builds; wall time %.1f s\n",
                e0, e_end, mean_contacts, max_contacts, mean_contacts * solver.time / tc,
                100.0 * max_spring_share, solver.neighbor_builds(), wall);
    auto line = [&](const char* what, bool pass, const std::string& text) {
      std::printf("%s %s: %s\n", pass ? "PASS" : "FAIL", what, text.c_str());
      ok = ok && pass;
    };
    char buf[256];
    std::snprintf(buf, sizeof buf, "%ld of %ld kept (tolerance: none lost)", n_end, n0);
    line("particles", n_end == n0 && n0 == opt.particles, buf);
    std::snprintf(buf, sizeof buf,
                  "max |E(t) - E(0)| / E(0) = %.3g at t = %.4g s over %ld samples (tolerance %g)",
                  worst, worst_t, samples, kTolerance);
    line("energy", worst <= kTolerance, buf);
    std::snprintf(buf, sizeof buf, "max |P_xy(t) - P_xy(0)| / sum m|v| = %.3g (tolerance %g)",
                  p_err, kMomentumTol);
    line("momentum_xy", p_err <= kMomentumTol, buf);
    std::snprintf(buf, sizeof buf, "max |omega| = %.3g rad/s with mu = 0 (tolerance 0)", w_max);
    line("no_rotation", w_max == 0.0, buf);
    std::snprintf(buf, sizeof buf, "%ld contacts at most at a sample (tolerance: > 0)",
                  max_contacts);
    line("collisions", max_contacts > 0, buf);
  }
  int fail = ok ? 0 : 1;
  MPI_Bcast(&fail, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return fail;
}

} // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  int rc = 1;
  try {
    rc = run(parse(argc, argv), rank);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "energy_box: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  MPI_Finalize();
  return rc;
}
