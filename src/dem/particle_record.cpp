#include "dem/particle_record.hpp"

namespace pstac::dem {

void pack_state(const ParticleStore& p, std::size_t i, const Vec3& shift,
                std::vector<double>& out) {
  const Vec3 x = p.x[i] + shift;
  // gids stay below 2^53, so doubles carry them (and materials, flags) exactly.
  out.insert(out.end(), {static_cast<double>(p.gid[i]),
                         x.x,
                         x.y,
                         x.z,
                         p.v[i].x,
                         p.v[i].y,
                         p.v[i].z,
                         p.w[i].x,
                         p.w[i].y,
                         p.w[i].z,
                         p.f[i].x,
                         p.f[i].y,
                         p.f[i].z,
                         p.t[i].x,
                         p.t[i].y,
                         p.t[i].z,
                         p.radius[i],
                         p.mass[i],
                         p.inertia[i],
                         static_cast<double>(p.material[i]),
                         static_cast<double>(p.flags[i])});
}

std::size_t unpack_state(const double* in, ParticleStore& p) {
  const std::size_t i = p.size();
  p.resize(i + 1);
  p.gid[i] = static_cast<std::int64_t>(in[0]);
  p.x[i] = {in[1], in[2], in[3]};
  p.v[i] = {in[4], in[5], in[6]};
  p.w[i] = {in[7], in[8], in[9]};
  p.f[i] = {in[10], in[11], in[12]};
  p.t[i] = {in[13], in[14], in[15]};
  p.radius[i] = in[16];
  p.mass[i] = in[17];
  p.inertia[i] = in[18];
  p.material[i] = static_cast<std::int32_t>(in[19]);
  p.flags[i] = static_cast<std::uint32_t>(in[20]);
  return kStateWords;
}

void pack_history(const ContactHistory& h, std::vector<double>& out) {
  out.insert(out.end(), {h.tangential.x, h.tangential.y, h.tangential.z, h.rolling.x, h.rolling.y,
                         h.rolling.z, h.microslip.x, h.microslip.y, h.microslip.z});
}

ContactHistory unpack_history(const double* in) {
  return {{in[0], in[1], in[2]}, {in[3], in[4], in[5]}, {in[6], in[7], in[8]}};
}

void pack_migrant(const ParticleStore& p, std::size_t i, std::span<const ContactHistory> walls,
                  std::span<const std::int64_t> partners, std::span<const ContactHistory> row,
                  const std::vector<std::vector<double>>& extra, std::vector<double>& out) {
  pack_state(p, i, {}, out);
  for (const ContactHistory& h : walls) pack_history(h, out);
  out.push_back(static_cast<double>(partners.size()));
  for (std::size_t k = 0; k < partners.size(); ++k) {
    out.push_back(static_cast<double>(partners[k]));
    pack_history(row[k], out);
  }
  for (const auto& e : extra) {
    out.push_back(static_cast<double>(e.size()));
    out.insert(out.end(), e.begin(), e.end());
  }
}

} // namespace pstac::dem
