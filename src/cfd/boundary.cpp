#include "cfd/boundary.hpp"

#include "cfd/grid_loops.hpp"
#include "core/error.hpp"

namespace pstac::cfd {

namespace {

// Calls f(x) for every stored index of `s` whose coordinate along axis a is `along`.
template <class F> void for_plane(const PatchArray& s, int a, int along, F&& f) {
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  std::array<int, 3> x{};
  x[a] = along;
  for (x[c] = s.first(c); x[c] < s.last(c); ++x[c])
    for (x[b] = s.first(b); x[b] < s.last(b); ++x[b]) f(x);
}

// The index `x` moved to coordinate `i` along axis a.
std::array<int, 3> at_axis(std::array<int, 3> x, int a, int i) {
  x[a] = i;
  return x;
}

// Centre coordinate of stored index x along axis b (or its face, for the face axis).
double coordinate(const FluidGrid& g, int b, int i, bool face) {
  return face ? g.face(b, i) : g.centre(b, i);
}

void fill_component(const FluidLayout& layout, const Side& side, int a, bool high, int c,
                    PatchArray& u, const PatchArray* eps) {
  const FluidGrid& g = layout.grid();
  const int n = g.cells(a), ng = g.ghost(a);
  const int b = (a + 1) % 3, d = (a + 2) % 3;
  const bool dirichlet = side.kind == SideKind::Wall || side.kind == SideKind::Inflow;
  auto prescribed = [&](const std::array<int, 3>& x) {
    return side_velocity(g, side, a, c, coordinate(g, b, x[b], c == b),
                         coordinate(g, d, x[d], c == d));
  };
  if (c == a) {
    const int ib = high ? n : 0;
    const int dir = high ? 1 : -1;
    for_plane(u, a, ib, [&](std::array<int, 3> x) {
      if (side.kind != SideKind::Outflow)
        u.at(x) = dirichlet ? prescribed(x) / (eps ? eps->at(x) : 1.0) : 0.0;
      const double ub = u.at(x);
      for (int m = 1; m <= ng; ++m)
        u.at(at_axis(x, a, ib + dir * m)) = 2.0 * ub - u.at(at_axis(x, a, ib - dir * m));
    });
    return;
  }
  // Tangential: ghost cell m outside mirrors cell m-1 inside about the wall.
  for (int m = 1; m <= ng; ++m) {
    const int ghost = high ? n - 1 + m : -m;
    const int mirror = high ? n - m : m - 1;
    for_plane(u, a, ghost, [&](std::array<int, 3> x) {
      const double inside = u.at(at_axis(x, a, mirror));
      u.at(x) = dirichlet ? 2.0 * prescribed(x) - inside : inside;
    });
  }
}

} // namespace

bool Boundaries::any_outflow(int dims) const {
  for (int a = 0; a < dims; ++a)
    for (int s = 0; s < 2; ++s)
      if (side[a][s].kind == SideKind::Outflow) return true;
  return false;
}

SideKind side_kind_from_name(const std::string& name) {
  if (name == "inflow") return SideKind::Inflow;
  if (name == "outflow") return SideKind::Outflow;
  if (name == "symmetry") return SideKind::Symmetry;
  if (name == "periodic") return SideKind::Periodic;
  return SideKind::Wall;
}

const char* side_kind_name(SideKind kind) {
  switch (kind) {
  case SideKind::Wall:
    return "wall";
  case SideKind::Inflow:
    return "inflow";
  case SideKind::Outflow:
    return "outflow";
  case SideKind::Symmetry:
    return "symmetry";
  case SideKind::Periodic:
    return "periodic";
  }
  return "?";
}

double side_velocity(const FluidGrid& g, const Side& side, int a, int c, double x_b, double x_c) {
  if (side.kind != SideKind::Wall && side.kind != SideKind::Inflow) return 0.0;
  double shape = 1.0;
  if (side.kind == SideKind::Inflow && side.profile == Profile::Parabolic) {
    // 4 s (1 - s) across each transverse axis that is bounded: 1 at the middle, 0 at the walls.
    const double xs[2] = {x_b, x_c};
    for (int t = 0; t < 2; ++t) {
      const int b = (a + 1 + t) % 3;
      if (g.periodic(b) || (g.dims() == 2 && b == 2)) continue;
      const double s = (xs[t] - g.lo(b)) / (g.hi(b) - g.lo(b));
      shape *= 4.0 * s * (1.0 - s);
    }
  }
  return shape * comp(side.velocity, c);
}

void apply_velocity_bc(const FluidLayout& layout, const Boundaries& bc, VelocityParts& u,
                       const VelocityParts* eps_face) {
  const int dims = layout.grid().dims();
  for (int a = 0; a < dims; ++a)
    for (int h = 0; h < 2; ++h)
      for (std::size_t k = 0; k < layout.local().size(); ++k) {
        if (!layout.on_boundary(static_cast<int>(k), a, h == 1)) continue;
        for (int c = 0; c < dims; ++c)
          fill_component(layout, bc.side[a][h], a, h == 1, c, u[c][k],
                         eps_face && c == a ? &(*eps_face)[c][k] : nullptr);
      }
}

void apply_pressure_bc(const FluidLayout& layout, const Boundaries& bc,
                       std::vector<PatchArray>& p) {
  const FluidGrid& g = layout.grid();
  for (int a = 0; a < g.dims(); ++a)
    for (int h = 0; h < 2; ++h)
      for (std::size_t k = 0; k < layout.local().size(); ++k) {
        if (!layout.on_boundary(static_cast<int>(k), a, h == 1)) continue;
        const double sign = bc.side[a][h].kind == SideKind::Outflow ? -1.0 : 1.0;
        const int n = g.cells(a);
        for (int m = 1; m <= g.ghost(a); ++m) {
          const int ghost = h == 1 ? n - 1 + m : -m;
          const int mirror = h == 1 ? n - m : m - 1;
          for_plane(p[k], a, ghost, [&](std::array<int, 3> x) {
            p[k].at(x) = sign * p[k].at(at_axis(x, a, mirror));
          });
        }
      }
}

} // namespace pstac::cfd
