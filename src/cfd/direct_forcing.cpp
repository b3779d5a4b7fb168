#include "cfd/direct_forcing.hpp"

#include "cfd/delta_kernel.hpp"
#include "cfd/grid_loops.hpp"

#include <algorithm>
#include <cmath>

namespace pstac::cfd {

namespace {

// The kernel's points and weights around a marker for component c (a staggered location).
struct Stencil {
  int first[3];
  int count[3];
  double w[3][5];
};

Stencil stencil(const FluidGrid& g, int c, const Vec3& x, const int cell[3]) {
  Stencil s{};
  for (int a = 0; a < 3; ++a) {
    if (g.dims() == 2 && a == 2) {
      s.first[a] = 0;
      s.count[a] = 1;
      s.w[a][0] = 1.0;
      continue;
    }
    const double h = g.width(a, cell[a]);
    s.first[a] = cell[a] - 2;
    s.count[a] = 5;
    for (int q = 0; q < 5; ++q) {
      const int i = s.first[a] + q;
      const double pos = a == c ? g.face(a, i) : g.centre(a, i);
      s.w[a][q] = roma_phi((pos - comp(x, a)) / h);
    }
  }
  return s;
}

template <class F> void for_stencil(const Stencil& s, F&& fn) {
  for (int qz = 0; qz < s.count[2]; ++qz)
    for (int qy = 0; qy < s.count[1]; ++qy)
      for (int qx = 0; qx < s.count[0]; ++qx) {
        const double w = s.w[0][qx] * s.w[1][qy] * s.w[2][qz];
        if (w != 0.0) fn(std::array<int, 3>{s.first[0] + qx, s.first[1] + qy, s.first[2] + qz}, w);
      }
}

} // namespace

DirectForcing::DirectForcing(const FluidLayout& layout, int iterations)
    : layout_(layout), iterations_(std::max(1, iterations)), local_of_(layout.patch_count(), -1) {
  for (std::size_t k = 0; k < layout.local().size(); ++k)
    local_of_[layout.local()[k]] = static_cast<int>(k);
}

std::vector<BodyLoad> DirectForcing::apply(const std::vector<ImmersedBody>& bodies,
                                           const FaceHalos& halos, double dt,
                                           VelocityParts& f) const {
  const FluidGrid& g = layout_.grid();
  const int dims = g.dims();
  // Markers of all bodies in one list: position, velocity, volume, cell and owning patch.
  struct M {
    Vec3 x, v;
    double volume;
    int body;
    int cell[3];
    int local; // local patch owning the marker's cell, or -1
  };
  std::vector<M> ms;
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (std::size_t l = 0; l < bodies[b].markers(); ++l) {
      M m{bodies[b].position(l),
          bodies[b].marker_velocity(l),
          bodies[b].volume[l],
          static_cast<int>(b),
          {0, 0, 0},
          -1};
      std::array<int, 3> pc{};
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        m.cell[a] = g.dims() == 2 && a == 2 ? 0 : g.cell_near(a, comp(m.x, a));
        int w = m.cell[a];
        if (g.periodic(a)) w = ((w % g.cells(a)) + g.cells(a)) % g.cells(a);
        if (w < 0 || w >= g.cells(a))
          inside = false;
        else
          pc[a] = layout_.patch_along(a, w);
      }
      if (inside) m.local = local_of_[layout_.patch_index(pc)];
      ms.push_back(m);
    }
  const std::size_t n = ms.size();
  // The kernel's weights do not change over the iterations: per marker and component, the
  // interpolation stencil (by the owner, around the patch's image of the marker) and the
  // spreading stencil, with the patch coordinate of each stencil line (-1: past a wall).
  std::vector<Stencil> interp(n * 3), spread(n * 3);
  std::vector<std::array<std::array<int, 5>, 3>> line_patch(n), line_index(n);
  std::vector<double> found(n, 0.0);
  for (std::size_t l = 0; l < n; ++l) {
    if (ms[l].local >= 0) {
      std::array<int, 3> home{ms[l].cell[0], ms[l].cell[1], ms[l].cell[2]};
      // The stored indices around a periodic image: shift the marker into the patch.
      Vec3 x = ms[l].x;
      for (int a = 0; a < 3; ++a)
        if (g.periodic(a) && (home[a] < 0 || home[a] >= g.cells(a))) {
          const int shift = home[a] < 0 ? g.cells(a) : -g.cells(a);
          comp_ref(x, a) += shift > 0 ? g.hi(a) - g.lo(a) : g.lo(a) - g.hi(a);
          home[a] += shift;
        }
      for (int c = 0; c < dims; ++c) interp[3 * l + c] = stencil(g, c, x, home.data());
      found[l] = 1.0;
    }
    for (int c = 0; c < dims; ++c) spread[3 * l + c] = stencil(g, c, ms[l].x, ms[l].cell);
    const Stencil& s0 = spread[3 * l];
    for (int a = 0; a < 3; ++a)
      for (int q = 0; q < s0.count[a]; ++q) {
        int i = s0.first[a] + q;
        if (g.periodic(a)) i = ((i % g.cells(a)) + g.cells(a)) % g.cells(a);
        const bool inside = i >= 0 && i < g.cells(a);
        line_index[l][a][q] = i;
        line_patch[l][a][q] = inside ? layout_.patch_along(a, i) : -1;
      }
  }
  // A marker outside every patch's domain cell (e.g. past a wall) is left unforced.
  MPI_Allreduce(MPI_IN_PLACE, found.data(), static_cast<int>(n), MPI_DOUBLE, MPI_SUM,
                layout_.comm());
  std::vector<double> total(n * 3, 0.0); // sum of f_l over the iterations
  for (int it = 0; it < iterations_; ++it) {
    // Interpolation by the owner of each marker's cell.
    std::vector<double> u(n * 3, 0.0);
    for (std::size_t l = 0; l < n; ++l) {
      if (ms[l].local < 0) continue;
      const int k = ms[l].local;
      for (int c = 0; c < dims; ++c) {
        double sum = 0.0;
        for_stencil(interp[3 * l + c],
                    [&](const std::array<int, 3>& i, double w) { sum += w * f[c][k].at(i); });
        u[3 * l + c] = sum;
      }
    }
    MPI_Allreduce(MPI_IN_PLACE, u.data(), static_cast<int>(u.size()), MPI_DOUBLE, MPI_SUM,
                  layout_.comm());
    std::vector<double> force(n * 3, 0.0);
    for (std::size_t l = 0; l < n; ++l)
      if (found[l] > 0.0)
        for (int c = 0; c < dims; ++c) {
          force[3 * l + c] = (comp(ms[l].v, c) - u[3 * l + c]) / dt;
          total[3 * l + c] += force[3 * l + c];
        }
    // Spreading onto this rank's own updated faces, marker by marker in a fixed order (so each
    // face sums its markers' parts in the same order on any layout): each stencil point goes
    // to the local patch that owns it, if any.
    for (std::size_t l = 0; l < n; ++l) {
      if (found[l] == 0.0) continue;
      double hvol = 1.0;
      for (int a = 0; a < 3; ++a)
        hvol *= g.width(a, std::clamp(ms[l].cell[a], -g.ghost(a), g.cells(a) + g.ghost(a) - 1));
      const auto& lp = line_patch[l];
      const auto& li = line_index[l];
      for (int c = 0; c < dims; ++c) {
        const double amount = dt * force[3 * l + c] * ms[l].volume / hvol;
        const Stencil& s = spread[3 * l + c];
        for (int qz = 0; qz < s.count[2]; ++qz) {
          if (lp[2][qz] < 0) continue;
          for (int qy = 0; qy < s.count[1]; ++qy) {
            if (lp[1][qy] < 0) continue;
            for (int qx = 0; qx < s.count[0]; ++qx) {
              if (lp[0][qx] < 0) continue;
              const double w = s.w[0][qx] * s.w[1][qy] * s.w[2][qz];
              if (w == 0.0) continue;
              const std::array<int, 3> i{li[0][qx], li[1][qy], li[2][qz]};
              if (!g.periodic(c) && i[c] == 0) continue; // a boundary face keeps its condition
              const int kk = local_of_[layout_.patch_index({lp[0][qx], lp[1][qy], lp[2][qz]})];
              if (kk >= 0) f[c][kk].at(i) += w * amount;
            }
          }
        }
      }
    }
    for (int c = 0; c < dims; ++c) halos[c]->exchange(f[c]);
  }
  std::vector<BodyLoad> loads(bodies.size());
  for (std::size_t l = 0; l < n; ++l) {
    Vec3 fl{total[3 * l], total[3 * l + 1], total[3 * l + 2]};
    fl *= -ms[l].volume; // the body feels the opposite of the force on the fluid
    BodyLoad& bl = loads[ms[l].body];
    bl.force += fl;
    bl.torque += cross(ms[l].x - bodies[ms[l].body].centre, fl);
  }
  return loads;
}

double DirectForcing::width_variation_near(const std::vector<ImmersedBody>& bodies) const {
  const FluidGrid& g = layout_.grid();
  double worst = 0.0;
  for (const ImmersedBody& b : bodies)
    for (std::size_t l = 0; l < b.markers(); ++l)
      for (int a = 0; a < g.dims(); ++a) {
        const int i = g.cell_near(a, comp(b.position(l), a));
        const double h = g.width(a, i);
        for (int q = -2; q <= 2; ++q) {
          const int j = std::clamp(i + q, -g.ghost(a), g.cells(a) + g.ghost(a) - 1);
          worst = std::max(worst, std::fabs(g.width(a, j) - h) / h);
        }
      }
  return worst;
}

} // namespace pstac::cfd
