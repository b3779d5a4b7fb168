#include "cfd/momentum.hpp"

#include "cfd/grid_loops.hpp"

#include <cmath>

namespace pstac::cfd {

namespace {

// Value carried through a face by transport velocity `vt`: central (weights wl, wr of the
// two sides) blended with the upwind side.
double face_value(double left, double right, double wl, double vt, double upwind) {
  const double central = wl * left + (1.0 - wl) * right;
  const double up = vt >= 0.0 ? left : right;
  return (1.0 - upwind) * central + upwind * up;
}

// d(F_c)/dt at face x of component c: (viscous - convective flux) / volume + g_c.
double momentum_rate(const FluidGrid& g, const MomentumParams& mp, const VelocityParts& u, int k,
                     int c, const std::array<int, 3>& x) {
  const PatchArray& uc = u[c][k];
  const int dims = g.dims();
  const double gap_c = g.centre_gap(c, x[c]); // control volume's length along c
  double widths[3];
  for (int a = 0; a < 3; ++a) widths[a] = a == c ? gap_c : g.width(a, x[a]);
  const double volume = widths[0] * widths[1] * widths[2];
  double flux = 0.0; // outward convective minus viscous, summed over the six faces
  const double u0 = uc.at(x);
  for (int d = 0; d < dims; ++d) {
    const double area = volume / widths[d];
    if (d == c) {
      // Faces of the control volume at the centres of cells i-1 and i.
      const double ue = uc.at(shifted(x, c, 1)), uw = uc.at(shifted(x, c, -1));
      const double te = 0.5 * (u0 + ue), tw = 0.5 * (uw + u0);
      const double conv =
          te * face_value(u0, ue, 0.5, te, mp.upwind) - tw * face_value(uw, u0, 0.5, tw, mp.upwind);
      const double visc = mp.nu * ((ue - u0) / g.width(c, x[c]) - (u0 - uw) / g.width(c, x[c] - 1));
      flux += area * (conv - visc);
      continue;
    }
    // Faces normal to d at the d-faces j and j+1 of cell j; the transport velocity is
    // component d interpolated from the centres of cells i-1 and i (along c) to face i.
    const PatchArray& ud = u[d][k];
    const double wlo = g.width(c, x[c]) / (g.width(c, x[c] - 1) + g.width(c, x[c]));
    auto transport = [&](int j_face) {
      std::array<int, 3> y = x;
      y[d] = j_face;
      return wlo * ud.at(shifted(y, c, -1)) + (1.0 - wlo) * ud.at(y);
    };
    const double un = uc.at(shifted(x, d, 1)), us = uc.at(shifted(x, d, -1));
    const double tn = transport(x[d] + 1), ts = transport(x[d]);
    // Central weights: linear interpolation between cell centres to the face.
    const int j = x[d];
    const double wn = g.width(d, j + 1) / (g.width(d, j) + g.width(d, j + 1));
    const double ws = g.width(d, j) / (g.width(d, j - 1) + g.width(d, j));
    const double conv =
        tn * face_value(u0, un, wn, tn, mp.upwind) - ts * face_value(us, u0, ws, ts, mp.upwind);
    const double visc =
        mp.nu * ((un - u0) / g.centre_gap(d, j + 1) - (u0 - us) / g.centre_gap(d, j));
    flux += area * (conv - visc);
  }
  const double body = mp.body_force ? (*mp.body_force)[c][k].at(x) : 0.0;
  return -flux / volume + comp(mp.acceleration, c) + body;
}

} // namespace

void tentative_velocity(const FluidLayout& layout, const Boundaries& bc, const MomentumParams& mp,
                        double dt, const VelocityParts& u, VelocityParts& f, VelocityParts* rate,
                        double prev_dt) {
  const double r = prev_dt > 0.0 ? dt / prev_dt : 0.0;
  const double now = 1.0 + 0.5 * r, before = -0.5 * r;
  const FluidGrid& g = layout.grid();
  const int dims = g.dims();
  for (std::size_t kk = 0; kk < layout.local().size(); ++kk) {
    const int k = static_cast<int>(kk);
    for (int c = 0; c < dims; ++c) {
      for_interior_faces(layout, k, c, [&](const std::array<int, 3>& x) {
        const double rn = momentum_rate(g, mp, u, k, c, x);
        if (!rate) {
          f[c][k].at(x) = u[c][k].at(x) + dt * rn;
          return;
        }
        double& prev = (*rate)[c][k].at(x);
        f[c][k].at(x) = u[c][k].at(x) + dt * (now * rn + before * prev);
        prev = rn;
      });
      // Boundary faces of component c (on the sides normal to c).
      for_boundary_faces(layout, k, c, [&](const std::array<int, 3>& x, bool high) {
        const bool outflow = bc.side[c][high ? 1 : 0].kind == SideKind::Outflow;
        f[c][k].at(x) = outflow ? f[c][k].at(shifted(x, c, high ? -1 : 1)) : u[c][k].at(x);
      });
    }
  }
}

} // namespace pstac::cfd
