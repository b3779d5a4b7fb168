#include "cfd/flow_solver.hpp"

#include "cfd/grid_loops.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pstac::cfd {

namespace {

// Velocity component a at the centre of cell x (mean of its two faces).
double centre_velocity(const VelocityParts& u, int k, int a, std::array<int, 3> x) {
  const double lo = u[a][k].at(x);
  x[a] += 1;
  return 0.5 * (lo + u[a][k].at(x));
}

} // namespace

FlowSolver::FlowSolver(const FluidLayout& layout, const Boundaries& bc,
                       const FlowSettings& settings)
    : layout_(layout), bc_(bc), settings_(settings), forcing_(layout, settings.forcing_iterations) {
  const int dims = layout.grid().dims();
  for (int c = 0; c < dims; ++c)
    face_halo_[c] = std::make_unique<FluidHalo>(layout, static_cast<Loc>(c));
  centre_halo_ = std::make_unique<FluidHalo>(layout, Loc::Centre);
  for (std::size_t k = 0; k < layout.local().size(); ++k) {
    for (int c = 0; c < dims; ++c) {
      u_[c].push_back(layout.make_array(static_cast<int>(k), static_cast<Loc>(c)));
      std::fill(u_[c].back().values().begin(), u_[c].back().values().end(),
                comp(settings.initial_velocity, c));
      f_[c].push_back(u_[c].back());
      rate_[c].push_back(layout.make_array(static_cast<int>(k), static_cast<Loc>(c)));
    }
    p_.push_back(layout.make_array(static_cast<int>(k), Loc::Centre));
    phi_.push_back(p_.back());
  }
  phi_owned_.assign(layout.owned_cells(), 0.0);
  number_ = cell_numbers(layout, *centre_halo_);
  const std::vector<PatchArray>& number = number_;
  solver_ =
      std::make_unique<PressureSolver>(layout.comm(), layout.owned_cells(), layout.first_cell(),
                                       pressure_matrix(layout, bc_, number), !bc_.any_outflow(dims),
                                       settings.rtol, settings.petsc_options);
  fill_velocity_ghosts(u_);
  limits_ = limits();
}

void FlowSolver::fill_velocity_ghosts(VelocityParts& u) const {
  for (int c = 0; c < layout_.grid().dims(); ++c) face_halo_[c]->exchange(u[c]);
  apply_velocity_bc(layout_, bc_, u, eps_face_[0].empty() ? nullptr : &eps_face_);
}

VelocityParts& FlowSolver::body_force() {
  if (body_[0].empty()) {
    for (int c = 0; c < layout_.grid().dims(); ++c)
      for (std::size_t k = 0; k < layout_.local().size(); ++k)
        body_[c].push_back(layout_.make_array(static_cast<int>(k), static_cast<Loc>(c)));
  }
  return body_;
}

void FlowSolver::set_fluid_fraction(const std::vector<PatchArray>& eps, double dt) {
  const FluidGrid& g = layout_.grid();
  const int dims = g.dims();
  if (eps_face_[0].empty()) {
    for (int c = 0; c < dims; ++c)
      for (std::size_t k = 0; k < layout_.local().size(); ++k)
        eps_face_[c].push_back(layout_.make_array(static_cast<int>(k), static_cast<Loc>(c)));
  }
  // d eps / dt over the last interval (none at the first call).
  if (!eps_.empty() && dt > 0.0) {
    deps_dt_ = eps;
    for (std::size_t k = 0; k < eps.size(); ++k)
      for (std::size_t j = 0; j < eps[k].values().size(); ++j)
        deps_dt_[k].values()[j] = (eps[k].values()[j] - eps_[k].values()[j]) / dt;
    prev_eps_dt_ = dt;
  }
  bool unchanged = !eps_.empty();
  for (std::size_t k = 0; k < eps.size() && unchanged; ++k)
    unchanged = eps[k].values() == eps_[k].values();
  eps_ = eps;
  // Unchanged (a fixed bed): the faces' values and the pressure matrix stand (decided on all
  // ranks together: the solver's set-up below is collective).
  int same = unchanged ? 1 : 0;
  MPI_Allreduce(MPI_IN_PLACE, &same, 1, MPI_INT, MPI_MIN, layout_.comm());
  if (same) return;
  // On the faces: the mean of the two cells (a wall's face: the cell inside).
  for (int c = 0; c < dims; ++c) {
    for (std::size_t kk = 0; kk < eps_face_[c].size(); ++kk) {
      PatchArray& ef = eps_face_[c][kk];
      const PatchArray& ec = eps[kk];
      auto stored = [&](const std::array<int, 3>& x) {
        for (int a = 0; a < 3; ++a)
          if (x[a] < ec.first(a) || x[a] >= ec.last(a)) return false;
        return true;
      };
      std::array<int, 3> f{};
      for (f[2] = ef.first(2); f[2] < ef.last(2); ++f[2])
        for (f[1] = ef.first(1); f[1] < ef.last(1); ++f[1])
          for (f[0] = ef.first(0); f[0] < ef.last(0); ++f[0]) {
            const std::array<int, 3> lo = shifted(f, c, -1);
            const bool has_lo = stored(lo) && (g.periodic(c) || f[c] > 0);
            const bool has_hi = stored(f) && (g.periodic(c) || f[c] < g.cells(c));
            ef.at(f) = has_lo && has_hi ? 0.5 * (ec.at(lo) + ec.at(f))
                       : has_lo         ? ec.at(lo)
                       : has_hi         ? ec.at(f)
                                        : 1.0;
          }
    }
    face_halo_[c]->exchange(eps_face_[c]);
  }
  fill_velocity_ghosts(u_); // an inflow's interstitial velocity follows the new fraction
  solver_ = std::make_unique<PressureSolver>(
      layout_.comm(), layout_.owned_cells(), layout_.first_cell(),
      pressure_matrix(layout_, bc_, number_, &eps_face_), !bc_.any_outflow(dims), settings_.rtol,
      settings_.petsc_options);
}

ImmersedBody& FlowSolver::body(std::size_t b) {
  return bodies_.at(b);
}

void FlowSolver::set_bodies(std::vector<ImmersedBody> bodies) {
  bodies_ = std::move(bodies);
  loads_.assign(bodies_.size(), BodyLoad{});
}

FlowSolver::Limits FlowSolver::limits() const {
  const FluidGrid& g = layout_.grid();
  const double nu = settings_.momentum.nu;
  const double inf = std::numeric_limits<double>::infinity();
  double visc = inf, adv = inf, central = inf;
  for (std::size_t kk = 0; kk < layout_.local().size(); ++kk) {
    const int k = static_cast<int>(kk);
    for_owned_cells(layout_, k, [&](const std::array<int, 3>& x) {
      double inv_h2 = 0.0, rate = 0.0, speed2 = 0.0;
      for (int a = 0; a < g.dims(); ++a) {
        const double h = g.width(a, x[a]);
        std::array<int, 3> y = x;
        y[a] += 1;
        const double ua = std::max(std::fabs(u_[a][k].at(x)), std::fabs(u_[a][k].at(y)));
        inv_h2 += 1.0 / (h * h);
        rate += ua / h;
        speed2 += ua * ua;
      }
      visc = std::min(visc, 1.0 / (2.0 * nu * inv_h2));
      if (rate > 0.0) adv = std::min(adv, 1.0 / rate);
      if (speed2 > 0.0) central = std::min(central, 2.0 * nu / speed2);
    });
  }
  double m[3] = {visc, adv, central};
  MPI_Allreduce(MPI_IN_PLACE, m, 3, MPI_DOUBLE, MPI_MIN, layout_.comm());
  return {std::min({m[0], m[1], m[2]}), std::min(0.5 * m[0], m[1])};
}

double FlowSolver::stable_dt() const {
  const Limits& l = limits_;
  switch (settings_.scheme) {
  case FlowSettings::Scheme::Euler:
    return settings_.safety * l.euler;
  case FlowSettings::Scheme::AB2:
    return settings_.safety * l.ab2;
  case FlowSettings::Scheme::Auto:
    break;
  }
  return settings_.safety * std::max(l.euler, l.ab2);
}

StepStats FlowSolver::step(double dt) {
  const int dims = layout_.grid().dims();
  StepStats st;
  bool ab2 = settings_.scheme == FlowSettings::Scheme::AB2;
  if (settings_.scheme == FlowSettings::Scheme::Auto)
    ab2 = dt > settings_.safety * limits_.euler * (1.0 + 1e-12);
  // The rate is kept every step, so that AB2 may follow an Euler step.
  MomentumParams mp = settings_.momentum;
  if (!body_[0].empty()) mp.body_force = &body_;
  tentative_velocity(layout_, bc_, mp, dt, u_, f_, &rate_, ab2 ? prev_dt_ : 0.0);
  prev_dt_ = dt;
  if (ab2) ++ab2_steps_;
  // Incremental pressure correction (van Kan 1986; the predictor Uhlmann 2005 forces): the
  // old pressure's gradient goes into the predictor, so the forcing sees it and the projection
  // adds only the increment's gradient. With the whole pressure in the projection instead,
  // every step re-opened the forced surface by dt grad p: at steady state a thin body under a
  // pressure difference (a bearing pad) leaked a quarter of the film's flux.
  correct_velocity(layout_, bc_, f_, p_, dt, f_);
  for (int c = 0; c < dims; ++c) face_halo_[c]->exchange(f_[c]);
  if (!bodies_.empty()) loads_ = forcing_.apply(bodies_, face_halo_, dt, f_);
  const bool vans = !eps_face_[0].empty();
  const std::vector<double> rhs = pressure_rhs(layout_, f_, dt, vans ? &eps_face_ : nullptr,
                                               vans && prev_eps_dt_ > 0.0 ? &deps_dt_ : nullptr);
  st.solve = solver_->solve(rhs, phi_owned_); // the last increment is the guess
  std::size_t i = 0;
  for (std::size_t kk = 0; kk < layout_.local().size(); ++kk)
    for_owned_cells(layout_, static_cast<int>(kk),
                    [&](const std::array<int, 3>& x) { phi_[kk].at(x) = phi_owned_[i++]; });
  centre_halo_->exchange(phi_);
  apply_pressure_bc(layout_, bc_, phi_); // homogeneous conditions: the sum keeps them
  double change = correct_velocity(layout_, bc_, f_, phi_, dt, u_);
  for (std::size_t kk = 0; kk < p_.size(); ++kk) {
    std::vector<double>& pv = p_[kk].values();
    const std::vector<double>& dv = phi_[kk].values();
    for (std::size_t j = 0; j < pv.size(); ++j) pv[j] += dv[j];
  }
  fill_velocity_ghosts(u_);
  MPI_Allreduce(MPI_IN_PLACE, &change, 1, MPI_DOUBLE, MPI_MAX, layout_.comm());
  st.change = change;
  st.divergence = max_divergence(layout_, u_, vans ? &eps_face_ : nullptr);
  limits_ = limits(); // of the new velocity: the next step's stable_dt() and scheme choice
  // Force-controlled bodies move under this step's load (an explicit one-step lag).
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    bodies_[b].advance(dt, {loads_[b].force * settings_.density,
                            loads_[b].torque * settings_.density, bodies_[b].centre});
  time_ += dt;
  ++steps_;
  return st;
}

double FlowSolver::kinetic_energy() const {
  const FluidGrid& g = layout_.grid();
  double e = 0.0;
  for (std::size_t kk = 0; kk < layout_.local().size(); ++kk) {
    const int k = static_cast<int>(kk);
    for_owned_cells(layout_, k, [&](const std::array<int, 3>& x) {
      double u2 = 0.0;
      for (int a = 0; a < g.dims(); ++a) u2 += std::pow(centre_velocity(u_, k, a, x), 2);
      e += 0.5 * u2 * g.width(0, x[0]) * g.width(1, x[1]) * g.width(2, x[2]);
    });
  }
  MPI_Allreduce(MPI_IN_PLACE, &e, 1, MPI_DOUBLE, MPI_SUM, layout_.comm());
  return e;
}

} // namespace pstac::cfd
