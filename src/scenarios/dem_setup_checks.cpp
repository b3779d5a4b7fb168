#include "scenarios/dem_setup_checks.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace pstac::scenarios {

namespace {

std::string vec_mm(const Vec3& v) {
  return fmt::format("({:.4g}, {:.4g}, {:.4g}) mm", v.x * 1e3, v.y * 1e3, v.z * 1e3);
}

// The region keys of the section, for the message: lo/hi of a box, base/radius/height else.
std::string region_keys(const config::Config& cfg, const std::string& s, const dem::Region& g) {
  return g.kind == dem::Region::Kind::Box ? cfg.where(s, "lo") + " and hi"
                                          : cfg.where(s, "base") + ", radius and height";
}

} // namespace

void check_insert_fits(const config::Config& cfg, const dem::InsertSpec& spec,
                       const dem::Domain& domain, const std::vector<dem::Wall>& walls) {
  const std::string s = "insert." + spec.name;
  const dem::Region& g = spec.region;
  const double scale = std::max({domain.length().x, domain.length().y, domain.length().z});
  const double tol = 1e-9 * scale;
  static const char* axis[] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (domain.periodic[a]) continue;
    const double lo = (&g.lo.x)[a], hi = (&g.hi.x)[a];
    const double dlo = (&domain.lo.x)[a], dhi = (&domain.hi.x)[a];
    if (lo < dlo - tol || hi > dhi + tol)
      throw InputError(fmt::format(
          "{}: the region spans {} to {} mm on the {} axis, outside [domain] {} to {} mm: "
          "particles placed there would be lost at once",
          region_keys(cfg, s, g), lo * 1e3, hi * 1e3, axis[a], dlo * 1e3, dhi * 1e3));
  }
  // The region's box corners against each plane: the whole region in front of it.
  for (std::size_t w = 0; w < walls.size(); ++w) {
    if (walls[w].type != dem::WallType::Plane) continue;
    double behind = 0.0;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner{c & 1 ? g.hi.x : g.lo.x, c & 2 ? g.hi.y : g.lo.y, c & 4 ? g.hi.z : g.lo.z};
      behind = std::min(behind, dot(corner - walls[w].point, walls[w].axis));
    }
    if (behind < -tol)
      throw InputError(
          fmt::format("{}: the region reaches {:.4g} mm behind [wall.{}] (the plane through {}): "
                      "particles would be placed behind the wall",
                      region_keys(cfg, s, g), -behind * 1e3, cfg.instances("wall").at(w),
                      vec_mm(walls[w].point)));
  }
  // A lattice that fills its region: hexagonal close packing puts one sphere of the
  // lattice spacing a in a volume a^3 / sqrt(2).
  if (spec.mode == dem::InsertSpec::Mode::Lattice) {
    const double a = spec.sizes.max_diameter() * (1.0 + spec.gap);
    const double fill = g.volume() * std::sqrt(2.0) / (a * a * a);
    const double n = spec.count > 0 ? std::min<double>(spec.count, fill) : fill;
    if (n > kMaxInsertedParticles)
      throw InputError(fmt::format("{}: the lattice would place about {:.3g} particles (more "
                                   "than {:.0e}): give a count, a smaller region or larger "
                                   "particles",
                                   cfg.where(s, "mode"), n, kMaxInsertedParticles));
  }
}

void check_contact_pairs(const config::Config& cfg, const std::vector<dem::InsertSpec>& specs,
                         const std::vector<dem::Wall>& walls,
                         const std::vector<int>& body_materials, const dem::MaterialTable& mats) {
  std::vector<std::pair<int, std::string>> others; // material, what brings it
  for (const auto& s : specs) others.push_back({s.material, "[insert." + s.name + "]"});
  const auto wall_names = cfg.instances("wall");
  for (std::size_t w = 0; w < walls.size(); ++w)
    others.push_back({walls[w].material, "[wall." + wall_names.at(w) + "]"});
  for (int b : body_materials) others.push_back({b, "a body (mesh or vessel)"});
  for (const auto& s : specs)
    for (const auto& [m, what] : others)
      if (!mats.pair(s.material, m).defined) {
        const std::string a = mats.materials[s.material].name, b = mats.materials[m].name;
        throw InputError(fmt::format("{}: no contact law between '{}' ([insert.{}]) and '{}' "
                                     "({}): add a [contact.{}.{}] section",
                                     cfg.source_file(), a, s.name, b, what, a, b));
      }
}

} // namespace pstac::scenarios
