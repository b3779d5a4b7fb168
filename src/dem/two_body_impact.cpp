#include "dem/two_body_impact.hpp"

#include "dem/contact/contact_law.hpp"
#include "dem/integrator.hpp"
#include "dem/sphere.hpp"

#include <cmath>

namespace pstac::dem {

namespace {

double inertia_of(const ImpactBody& b) {
  return sphere_inertia(b.mass, b.radius);
}

// Contact of i with j as contact_force() wants it; overlap <= 0 means apart.
ContactInput contact_of(const ImpactBody& i, const ImpactBody& j, double dt) {
  const double mj = j.free ? j.mass : 0.0;
  if (j.radius <= 0.0)
    return sphere_wall_contact({0.0, 0.0, 1.0}, i.radius - i.x.z, i.radius, i.mass, i.v, i.w, {},
                               {}, dt);
  const Vec3 dx = i.x - j.x;
  const double dist = norm(dx);
  return sphere_sphere_contact(dx, dist, i.radius, j.radius, i.mass, mj, i.v, j.v, i.w, j.w, dt);
}

} // namespace

ImpactTrace integrate_impact(const PairParams& p, ImpactBody i, ImpactBody j,
                             const ImpactSettings& s) {
  const Vec3 zero{};
  const double inertia_i = inertia_of(i);
  const double inertia_j = j.radius > 0.0 ? inertia_of(j) : 0.0;
  const bool move_j = j.free && j.radius > 0.0;
  Vec3 fi{}, ti{}, fj{}, tj{};
  ContactHistory h{};
  ImpactTrace res;
  double t_now = 0.0, t_start = 0.0;
  double overlap_prev = contact_of(i, j, s.dt).overlap;
  const long max_steps = static_cast<long>(std::ceil(s.t_max / s.dt));
  for (long step = 0; step < max_steps; ++step) {
    half_kick(i.v, i.w, fi, ti, i.mass, inertia_i, zero, s.dt, s.rotation);
    drift(i.x, i.v, s.dt);
    if (move_j) {
      half_kick(j.v, j.w, fj, tj, j.mass, inertia_j, zero, s.dt, s.rotation);
      drift(j.x, j.v, s.dt);
    }
    t_now += s.dt;
    const ContactInput c = contact_of(i, j, s.dt);
    if (c.overlap > 0.0) {
      if (!res.touched) {
        res.touched = true;
        res.n0 = c.n;
        t_start = t_now - s.dt * c.overlap / (c.overlap - overlap_prev);
        h = ContactHistory{};
      }
      const ContactOutput out = contact_force(p, c, h);
      fi = out.force;
      ti = out.torque_t + out.torque_r;
      if (move_j) {
        // j's lever is a_j = r_j - δ/2 on the other side of the contact point.
        const double a_i = i.radius - 0.5 * c.overlap, a_j = j.radius - 0.5 * c.overlap;
        fj = -out.force;
        tj = out.torque_t * (a_j / a_i) - out.torque_r;
      }
      res.force_peak = std::fmax(res.force_peak, out.normal_force);
      if (s.keep_samples) res.samples.push_back({t_now - t_start, c.overlap, out.normal_force});
    } else {
      fi = ti = fj = tj = {};
      if (res.touched) {
        res.contact_time = t_now - s.dt * (-c.overlap) / (overlap_prev - c.overlap) - t_start;
        res.separated = true;
        break;
      }
    }
    half_kick(i.v, i.w, fi, ti, i.mass, inertia_i, zero, s.dt, s.rotation);
    if (move_j) half_kick(j.v, j.w, fj, tj, j.mass, inertia_j, zero, s.dt, s.rotation);
    overlap_prev = c.overlap;
  }
  res.i = i;
  res.j = j;
  return res;
}

double undamped_contact_time(const PairParams& p, double r_i, double m_i, double r_j, double m_j,
                             double v_n) {
  const double m_eq = equivalent_mass(m_i, m_j);
  if (p.normal == NormalLaw::Hertz) {
    const double r_eq = equivalent_radius(r_i, r_j);
    const double delta_max =
        std::pow(15.0 * m_eq * v_n * v_n / (16.0 * p.e_star * std::sqrt(r_eq)), 0.4);
    // 2 (δ_max / v) ∫0^1 du / sqrt(1 - u^{5/2}) = 2 (δ_max / v) (2/5) B(2/5, 1/2).
    const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);
    return 2.0 * integral * delta_max / v_n;
  }
  const double kn = linear_stiffness(p, m_eq, pair_diameter(r_i, r_j));
  return kPi / std::sqrt(kn / m_eq);
}

} // namespace pstac::dem
