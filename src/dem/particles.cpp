#include "dem/particles.hpp"

#include "dem/sphere.hpp"

namespace pstac::dem {

std::size_t ParticleStore::add(std::int64_t id, const Vec3& pos, double r, double density, int mat,
                               std::uint32_t flag) {
  const double m = sphere_mass(density, r);
  gid.push_back(id);
  x.push_back(pos);
  v.push_back({});
  w.push_back({});
  f.push_back({});
  t.push_back({});
  radius.push_back(r);
  mass.push_back(m);
  inertia.push_back(sphere_inertia(m, r));
  material.push_back(mat);
  flags.push_back(flag);
  return gid.size() - 1;
}

void ParticleStore::resize(std::size_t n) {
  gid.resize(n);
  x.resize(n);
  v.resize(n);
  w.resize(n);
  f.resize(n);
  t.resize(n);
  radius.resize(n);
  mass.resize(n);
  inertia.resize(n);
  material.resize(n);
  flags.resize(n);
}

void ParticleStore::reserve(std::size_t n) {
  gid.reserve(n);
  x.reserve(n);
  v.reserve(n);
  w.reserve(n);
  f.reserve(n);
  t.reserve(n);
  radius.reserve(n);
  mass.reserve(n);
  inertia.reserve(n);
  material.reserve(n);
  flags.reserve(n);
}

void ParticleStore::swap_remove(std::size_t i) {
  const std::size_t last = size() - 1;
  if (i != last) {
    gid[i] = gid[last];
    x[i] = x[last];
    v[i] = v[last];
    w[i] = w[last];
    f[i] = f[last];
    t[i] = t[last];
    radius[i] = radius[last];
    mass[i] = mass[last];
    inertia[i] = inertia[last];
    material[i] = material[last];
    flags[i] = flags[last];
  }
  resize(last);
}

namespace {
template <class T> void apply(std::vector<T>& v, const std::vector<std::int32_t>& order) {
  std::vector<T> out(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}
} // namespace

void ParticleStore::permute(const std::vector<std::int32_t>& order) {
  apply(gid, order);
  apply(x, order);
  apply(v, order);
  apply(w, order);
  apply(f, order);
  apply(t, order);
  apply(radius, order);
  apply(mass, order);
  apply(inertia, order);
  apply(material, order);
  apply(flags, order);
}

void ParticleStore::clear_forces() {
  for (auto& a : f) a = {};
  for (auto& a : t) a = {};
}

} // namespace pstac::dem
