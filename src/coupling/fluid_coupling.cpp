#include "coupling/fluid_coupling.hpp"

#include "cfd/grid_loops.hpp"
#include "cfd/momentum.hpp"
#include "core/error.hpp"
#include "coupling/deposition.hpp"
#include "coupling/drag_laws.hpp"
#include "dem/contact/pair_geometry.hpp"

#include <algorithm>
#include <cmath>

namespace pstac::coupling {

using cfd::Loc;
using cfd::PatchArray;

namespace {

std::vector<PatchArray> zero_parts(const cfd::FluidLayout& layout, Loc loc) {
  std::vector<PatchArray> parts;
  for (std::size_t k = 0; k < layout.local().size(); ++k)
    parts.push_back(layout.make_array(static_cast<int>(k), loc));
  return parts;
}

} // namespace

FluidCoupling::FluidCoupling(cfd::FlowSolver& flow, const CouplingSettings& settings)
    : flow_(flow), settings_(settings) {
  const cfd::FluidLayout& layout = flow.layout();
  if (layout.grid().dims() != 3)
    throw InputError("the particle-fluid coupling needs a 3D fluid grid ([grid] dims = 3)");
  solid_ = zero_parts(layout, Loc::Centre);
  drag_coef_ = solid_;
  for (int c = 0; c < 3; ++c) {
    grad_p_[c] = zero_parts(layout, static_cast<Loc>(c));
    impulse_[c] = zero_parts(layout, static_cast<Loc>(c));
  }
  flow_.body_force(); // allocated (zero) now: every rank steps with the same fields
  after_fluid_step();
}

void FluidCoupling::add_forces(dem::ParticleStore& p, const std::vector<std::int32_t>& owned,
                               double dt) {
  const cfd::FluidLayout& layout = flow_.layout();
  const double rho = settings_.density, mu = settings_.viscosity;
  drag_ = {};
  pressure_ = {};
  if (!active_) return;
  for (const std::int32_t i : owned) {
    const Vec3 x = p.x[i];
    const double r = p.radius[i];
    const double d = 2.0 * r, volume = 4.0 / 3.0 * dem::kPi * r * r * r;
    // The tent around x once per field location: every field at a location shares it.
    const Footprint at_face[3] = {footprint(layout, grad_p_[0], x, Loc::FaceX),
                                  footprint(layout, grad_p_[1], x, Loc::FaceY),
                                  footprint(layout, grad_p_[2], x, Loc::FaceZ)};
    const Footprint at_centre = footprint(layout, solid_, x, Loc::Centre);
    Vec3 u, grad;
    for (int c = 0; c < 3; ++c) {
      cfd::comp_ref(u, c) = gather(at_face[c], flow_.velocity()[c]);
      cfd::comp_ref(grad, c) = gather(at_face[c], grad_p_[c]);
    }
    const Vec3 slip = u - p.v[i];
    Vec3 drag;
    if (settings_.drag == DragLaw::SchillerNaumann) {
      drag = schiller_naumann_force(slip, d, rho, mu);
    } else {
      const double eps =
          std::clamp(1.0 - gather(at_centre, solid_), settings_.min_fluid_fraction, 1.0);
      drag = settings_.drag == DragLaw::DiFelice ? di_felice_force(slip, d, rho, mu, eps)
                                                 : gidaspow_force(slip, d, rho, mu, eps);
    }
    const Vec3 fp = grad * (-volume * rho); // -V grad p, p = rho * kinematic pressure
    p.f[i] += drag + fp;
    drag_ += drag;
    pressure_ += fp;
    const double slip_speed = norm(slip);
    if (slip_speed > 0.0) deposit(at_centre, drag_coef_, norm(drag) / slip_speed * dt);
    if (settings_.two_way) {
      // The reaction -drag per fluid mass, as an impulse over this step (momentum kept: the
      // fluid receives exactly what the particles took, walls' faces aside).
      for (int c = 0; c < 3; ++c) deposit(at_face[c], impulse_[c], -cfd::comp(drag, c) * dt / rho);
    }
  }
  impulse_time_ += dt;
}

void FluidCoupling::reduce(MPI_Comm comm) {
  double v[6] = {drag_.x, drag_.y, drag_.z, pressure_.x, pressure_.y, pressure_.z};
  MPI_Allreduce(MPI_IN_PLACE, v, 6, MPI_DOUBLE, MPI_SUM, comm);
  drag_ = {v[0], v[1], v[2]};
  pressure_ = {v[3], v[4], v[5]};
}

void FluidCoupling::update_fields(const dem::ParticleStore& p,
                                  const std::vector<std::int32_t>& owned) {
  const cfd::FluidLayout& layout = flow_.layout();
  const cfd::FluidGrid& g = layout.grid();
  std::vector<Vec3> x;
  std::vector<double> volume;
  for (const std::int32_t i : owned) {
    x.push_back(p.x[i]);
    volume.push_back(4.0 / 3.0 * dem::kPi * std::pow(p.radius[i], 3));
  }
  solid_ = coupling::solid_fraction(layout, flow_.centre_halo(), x, volume);
  flow_.centre_halo().exchange(solid_);
  if (settings_.volume_averaged) {
    std::vector<PatchArray> eps = solid_;
    for (PatchArray& e : eps)
      for (double& v : e.values()) v = std::max(settings_.min_fluid_fraction, 1.0 - v);
    flow_.set_fluid_fraction(eps, impulse_time_);
  }
  double m = 0.0;
  for (std::size_t k = 0; k < solid_.size(); ++k)
    cfd::for_owned_cells(layout, static_cast<int>(k),
                         [&](const std::array<int, 3>& c) { m = std::max(m, solid_[k].at(c)); });
  MPI_Allreduce(&m, &max_solid_, 1, MPI_DOUBLE, MPI_MAX, layout.comm());
  flow_.centre_halo().accumulate(drag_coef_);
  double rate = 0.0;
  if (impulse_time_ > 0.0)
    for (std::size_t k = 0; k < drag_coef_.size(); ++k)
      cfd::for_owned_cells(layout, static_cast<int>(k), [&](const std::array<int, 3>& c) {
        const double eps = std::max(settings_.min_fluid_fraction, 1.0 - solid_[k].at(c));
        const double vol = g.width(0, c[0]) * g.width(1, c[1]) * g.width(2, c[2]);
        rate =
            std::max(rate, drag_coef_[k].at(c) / (impulse_time_ * eps * settings_.density * vol));
      });
  for (PatchArray& a : drag_coef_) std::fill(a.values().begin(), a.values().end(), 0.0);
  MPI_Allreduce(&rate, &max_rate_, 1, MPI_DOUBLE, MPI_MAX, layout.comm());

  // The reaction: impulses summed into their owners, over each face's control volume (it
  // spans the centres on either side along the face's axis) and the time they gathered over.
  cfd::VelocityParts& body = flow_.body_force();
  for (int c = 0; c < 3; ++c) {
    flow_.face_halos()[c]->accumulate(impulse_[c]);
    for (std::size_t kk = 0; kk < body[c].size(); ++kk) {
      const int k = static_cast<int>(kk);
      std::fill(body[c][kk].values().begin(), body[c][kk].values().end(), 0.0);
      if (impulse_time_ > 0.0)
        cfd::for_interior_faces(layout, k, c, [&](const std::array<int, 3>& f) {
          double cv = 1.0;
          for (int a = 0; a < 3; ++a) cv *= a == c ? g.centre_gap(a, f[a]) : g.width(a, f[a]);
          const double eps =
              settings_.volume_averaged ? flow_.face_fluid_fraction()[c][kk].at(f) : 1.0;
          body[c][kk].at(f) = impulse_[c][kk].at(f) / (cv * impulse_time_ * eps);
        });
      std::fill(impulse_[c][kk].values().begin(), impulse_[c][kk].values().end(), 0.0);
    }
  }
  impulse_time_ = 0.0;
}

void FluidCoupling::after_fluid_step() {
  const cfd::FluidLayout& layout = flow_.layout();
  const cfd::FluidGrid& g = layout.grid();
  const std::vector<PatchArray>& p = flow_.kinematic_pressure();
  for (int c = 0; c < 3; ++c) {
    for (std::size_t kk = 0; kk < grad_p_[c].size(); ++kk) {
      const int k = static_cast<int>(kk);
      PatchArray& gr = grad_p_[c][kk];
      cfd::for_interior_faces(layout, k, c, [&](const std::array<int, 3>& f) {
        gr.at(f) = (p[kk].at(f) - p[kk].at(cfd::shifted(f, c, -1))) / g.centre_gap(c, f[c]);
      });
      // A wall's face holds the Neumann condition's zero gradient, not the fluid's (a bed on the
      // floor would lose its buoyancy): it takes the gradient of the face inside.
      cfd::for_boundary_faces(layout, k, c, [&](const std::array<int, 3>& f, bool high) {
        const std::array<int, 3> in = cfd::shifted(f, c, high ? -1 : 1);
        gr.at(f) = (p[kk].at(in) - p[kk].at(cfd::shifted(in, c, -1))) / g.centre_gap(c, in[c]);
      });
    }
    flow_.face_halos()[c]->exchange(grad_p_[c]);
  }
}

} // namespace pstac::coupling
