#include "cfd/pressure_poisson.hpp"

#include "cfd/grid_loops.hpp"

#include <algorithm>
#include <cmath>

namespace pstac::cfd {

namespace {

double face_area(const FluidGrid& g, const std::array<int, 3>& x, int a) {
  double area = 1.0;
  for (int b = 0; b < 3; ++b)
    if (b != a) area *= g.width(b, x[b]);
  return area;
}

} // namespace

std::vector<PatchArray> cell_numbers(const FluidLayout& layout, const FluidHalo& centre_halo) {
  std::vector<PatchArray> number;
  for (std::size_t k = 0; k < layout.local().size(); ++k) {
    number.push_back(layout.make_array(static_cast<int>(k), Loc::Centre));
    std::fill(number.back().values().begin(), number.back().values().end(), -1.0);
    for_owned_cells(layout, static_cast<int>(k), [&](const std::array<int, 3>& x) {
      number.back().at(x) =
          static_cast<double>(layout.cell_number(static_cast<int>(k), x[0], x[1], x[2]));
    });
  }
  centre_halo.exchange(number);
  return number;
}

std::vector<MatrixEntry> pressure_matrix(const FluidLayout& layout, const Boundaries& bc,
                                         const std::vector<PatchArray>& number,
                                         const VelocityParts* weight) {
  const FluidGrid& g = layout.grid();
  std::vector<MatrixEntry> out;
  for (std::size_t kk = 0; kk < layout.local().size(); ++kk) {
    const int k = static_cast<int>(kk);
    for_owned_cells(layout, k, [&](const std::array<int, 3>& x) {
      const auto row = static_cast<std::int64_t>(number[k].at(x));
      double diag = 0.0;
      for (int a = 0; a < g.dims(); ++a)
        for (int s = -1; s <= 1; s += 2) {
          const std::array<int, 3> y = shifted(x, a, s);
          const bool outside = !g.periodic(a) && (y[a] < 0 || y[a] >= g.cells(a));
          // The face between x and y: x's low face (s = -1) or its high face, y's low one.
          const double w = weight ? (*weight)[a][k].at(s > 0 ? y : x) : 1.0;
          const double coef =
              w * face_area(g, x, a) / std::fabs(g.centre(a, y[a]) - g.centre(a, x[a]));
          if (outside) {
            // p = 0 on the face: the mirrored ghost holds -p.
            if (bc.side[a][s > 0 ? 1 : 0].kind == SideKind::Outflow) diag += 2.0 * coef;
            continue;
          }
          diag += coef;
          out.push_back({row, static_cast<std::int64_t>(number[k].at(y)), -coef});
        }
      out.push_back({row, row, diag});
    });
  }
  return out;
}

std::vector<double> pressure_rhs(const FluidLayout& layout, const VelocityParts& f, double dt,
                                 const VelocityParts* weight,
                                 const std::vector<PatchArray>* source) {
  const FluidGrid& g = layout.grid();
  std::vector<double> b;
  b.reserve(layout.owned_cells());
  for (std::size_t kk = 0; kk < layout.local().size(); ++kk) {
    const int k = static_cast<int>(kk);
    for_owned_cells(layout, k, [&](const std::array<int, 3>& x) {
      double net = 0.0;
      for (int a = 0; a < g.dims(); ++a) {
        const std::array<int, 3> hi = shifted(x, a, 1);
        const double whi = weight ? (*weight)[a][k].at(hi) : 1.0;
        const double wlo = weight ? (*weight)[a][k].at(x) : 1.0;
        net += face_area(g, x, a) * (whi * f[a][k].at(hi) - wlo * f[a][k].at(x));
      }
      if (source)
        net += (*source)[k].at(x) * g.width(0, x[0]) * g.width(1, x[1]) * g.width(2, x[2]);
      b.push_back(-net / dt);
    });
  }
  return b;
}

double correct_velocity(const FluidLayout& layout, const Boundaries& bc, const VelocityParts& f,
                        const std::vector<PatchArray>& p, double dt, VelocityParts& u) {
  const FluidGrid& g = layout.grid();
  double change = 0.0;
  for (std::size_t kk = 0; kk < layout.local().size(); ++kk) {
    const int k = static_cast<int>(kk);
    const Patch& pa = layout.local_patch(k);
    for (int c = 0; c < g.dims(); ++c) {
      const PatchArray& fc = f[c][k];
      PatchArray& uc = u[c][k];
      std::array<int, 3> lo = pa.lo, hi{};
      for (int a = 0; a < 3; ++a) hi[a] = pa.lo[a] + pa.n[a];
      // Boundary faces stay as set, except outflow faces, which the pressure drives.
      if (layout.on_boundary(k, c, false) && bc.side[c][0].kind != SideKind::Outflow) lo[c] = 1;
      if (layout.on_boundary(k, c, true) && bc.side[c][1].kind == SideKind::Outflow)
        hi[c] = g.cells(c) + 1;
      std::array<int, 3> x{};
      for (x[2] = lo[2]; x[2] < hi[2]; ++x[2])
        for (x[1] = lo[1]; x[1] < hi[1]; ++x[1])
          for (x[0] = lo[0]; x[0] < hi[0]; ++x[0]) {
            const double next =
                fc.at(x) - dt * (p[k].at(x) - p[k].at(shifted(x, c, -1))) / g.centre_gap(c, x[c]);
            change = std::max(change, std::fabs(next - uc.at(x)));
            uc.at(x) = next;
          }
    }
  }
  return change;
}

double max_divergence(const FluidLayout& layout, const VelocityParts& u,
                      const VelocityParts* weight) {
  const FluidGrid& g = layout.grid();
  double worst = 0.0;
  for (std::size_t kk = 0; kk < layout.local().size(); ++kk) {
    const int k = static_cast<int>(kk);
    for_owned_cells(layout, k, [&](const std::array<int, 3>& x) {
      double net = 0.0, area = 0.0;
      for (int a = 0; a < g.dims(); ++a) {
        const double A = face_area(g, x, a);
        const std::array<int, 3> hi = shifted(x, a, 1);
        const double whi = weight ? (*weight)[a][k].at(hi) : 1.0;
        const double wlo = weight ? (*weight)[a][k].at(x) : 1.0;
        net += A * (whi * u[a][k].at(hi) - wlo * u[a][k].at(x));
        area = std::max(area, A);
      }
      worst = std::max(worst, std::fabs(net) / area);
    });
  }
  MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, layout.comm());
  return worst;
}

} // namespace pstac::cfd
