// [material.NAME] and [contact.A.B] schema, and the symmetric pair table built from them.
#include "dem/materials.hpp"

#include "core/error.hpp"
#include "dem/contact/pair_setup.hpp"

#include <algorithm>
#include <initializer_list>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace pstac::dem {

namespace {

using config::Dim;
using config::KeySpec;
using config::Type;

// Adds or replaces a key, so that calling add_material_schema twice is harmless.
void put(config::SectionSpec& s, KeySpec k) {
  for (auto& existing : s.keys)
    if (existing.name == k.name) {
      existing = std::move(k);
      return;
    }
  s.keys.push_back(std::move(k));
}

KeySpec real(std::string name, Dim dim, std::string def, double lo, double hi, std::string help) {
  KeySpec k;
  k.name = std::move(name);
  k.type = Type::Real;
  k.dim = dim;
  k.default_value = std::move(def);
  k.min = lo;
  k.max = hi;
  k.help = std::move(help);
  return k;
}

KeySpec required_real(std::string name, Dim dim, double lo, double hi, std::string help) {
  KeySpec k = real(std::move(name), dim, "", lo, hi, std::move(help));
  k.required = true;
  return k;
}

KeySpec choice(std::string name, std::vector<std::string> choices, std::string help) {
  KeySpec k;
  k.name = std::move(name);
  k.type = Type::Choice;
  k.default_value = choices.front();
  k.choices = std::move(choices);
  k.help = std::move(help);
  return k;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// "file:line" of a key as the user wrote it, or the config file when it came from a default
// or a --set override.
std::string where(const config::Config& cfg, const std::string& section, const std::string& key) {
  if (cfg.has(section, key)) {
    const config::Location& loc = cfg.value(section, key).where;
    if (loc.line > 0) return loc.file + ":" + std::to_string(loc.line);
    if (!loc.file.empty()) return loc.file;
  }
  return cfg.source_file();
}

// Where a contact section was written: the first of its required keys that has a line.
std::string section_where(const config::Config& cfg, const std::string& section) {
  for (const char* key : {"restitution", "friction", "normal"}) {
    if (!cfg.has(section, key)) continue;
    const config::Location& loc = cfg.value(section, key).where;
    if (loc.line > 0) return loc.file + ":" + std::to_string(loc.line);
  }
  return cfg.source_file();
}

double positive(const config::Config& cfg, const std::string& section, const std::string& key) {
  const double v = cfg.real(section, key);
  if (!(v > 0.0))
    throw InputError(where(cfg, section, key) + ": [" + section + "] " + key +
                     " must be > 0 (got " + cfg.value(section, key).text + ")");
  return v;
}

template <class Enum>
Enum pick(const config::Config& cfg, const std::string& section, const std::string& key,
          std::initializer_list<std::pair<const char*, Enum>> options) {
  const std::string& text = cfg.string(section, key);
  for (const auto& [name, value] : options)
    if (text == name) return value;
  // The loader has already checked the choice; reaching here means schema and code disagree.
  throw InputError(where(cfg, section, key) + ": [" + section + "] " + key + " = '" + text +
                   "' is not handled");
}

} // namespace

int MaterialTable::index(const std::string& name, const std::string& context) const {
  for (int i = 0; i < count(); ++i)
    if (materials[i].name == name) return i;
  std::string known;
  for (const auto& m : materials) known += (known.empty() ? "" : ", ") + m.name;
  throw InputError(context + ": unknown material '" + name +
                   "' (materials: " + (known.empty() ? "none" : known) + ")");
}

void add_material_schema(config::Schema& schema) {
  config::SectionSpec& m = schema.section("material");
  m.family = true;
  m.instance_parts = 1;
  m.required = true;
  m.help = "A material of particles or walls: [material.NAME]. Walls are materials too.";
  put(m, required_real("density", Dim::Density, 0.0, kInf, "Density (> 0)."));
  put(m, real("youngs_modulus", Dim::Pressure, "", 0.0, kInf,
              "Young's modulus (> 0). No default: needed only by normal = hertz contacts, "
              "which fail without it."));
  put(m, real("poisson", Dim::None, "0.3", 0.0, 0.5, "Poisson's ratio (Hertz and Mindlin)."));

  config::SectionSpec& c = schema.section("contact");
  c.family = true;
  c.instance_parts = 2;
  c.required = false;
  c.help = "Contact law of a material pair: [contact.A.B] serves A-B and B-A (give one of "
           "them). Two materials with no section between them may not touch.";
  put(c, choice("normal", {"linear", "hertz"},
                "Normal law: linear spring-dashpot (thesis eqs. 6.1-6.3) or Hertz with "
                "restitution-matched damping."));
  put(c, choice("tangential", {"slider", "history", "microslip"},
                "Tangential law: pure Coulomb slider (thesis eq. 6.4), spring with history "
                "(Cundall-Strack; Mindlin stiffness with hertz), or Mindlin-Deresiewicz "
                "micro-slip (stiffness falling towards the Coulomb limit, Masing unloading; CPU "
                "backend only)."));
  put(c, choice("rolling", {"none", "constant", "elastic_plastic"},
                "Rolling resistance: none, constant directional torque, or elastic-plastic "
                "spring-dashpot (Ai et al. 2011)."));
  put(c, choice("cohesion", {"none", "sjkr", "pulloff"},
                "Cohesion: none, SJKR (energy density x contact area) or constant pull-off "
                "force c pi W R*."));
  put(c, required_real("restitution", Dim::None, 0.0, 1.0,
                       "Normal coefficient of restitution (matched exactly by both normal laws; "
                       "0 = critically damped)."));
  put(c, required_real("friction", Dim::None, 0.0, 10.0, "Coulomb sliding friction coefficient."));
  put(c, real("v_max", Dim::Velocity, "20mm/s", 0.0, kInf,
              "Linear law: V_max of eq. 6.1 (> 0; thesis section 6.4 uses 20 mm/s)."));
  put(c, real("delta_max_ratio", Dim::None, "0.005", 0.0, 1.0,
              "Linear law: Delta_max / pair diameter of eq. 6.1, in (0, 1] (thesis: 0.5 %)."));
  put(c, real("kn", Dim::None, "0", 0.0, kInf,
              "Linear law: normal stiffness in N/m; 0 = from v_max and delta_max_ratio."));
  put(c, real("kt_ratio", Dim::None, "0.2857142857142857", 0.0, kInf,
              "Linear law with tangential = history: kt = kt_ratio * Kn (default 2/7)."));
  put(c, real("gt_ratio", Dim::None, "0", 0.0, kInf,
              "Tangential = history: tangential dashpot = gt_ratio * normal dashpot."));
  put(c, real("rolling_friction", Dim::None, "0", 0.0, kInf,
              "Rolling friction coefficient mu_r: torque limit mu_r R* |Fn|."));
  put(c, real("rolling_stiffness_factor", Dim::None, "2.25", 0.0, kInf,
              "Rolling = elastic_plastic: k_r = factor * Kn * (mu_r R*)^2."));
  put(c, real("rolling_damping_ratio", Dim::None, "0", 0.0, kInf,
              "Rolling = elastic_plastic: dashpot = ratio * 2 sqrt(I_r k_r)."));
  put(c, real("cohesion_energy_density", Dim::EnergyDensity, "0", 0.0, kInf,
              "Cohesion = sjkr: k_c in F = k_c * contact area."));
  put(c, real("work_of_adhesion", Dim::SurfaceEnergy, "0", 0.0, kInf,
              "Cohesion = pulloff: W in F = c pi W R*."));
  put(c, real("pulloff_coefficient", Dim::None, "1.5", 0.0, kInf,
              "Cohesion = pulloff: c in F = c pi W R* (1.5 JKR, 2 DMT)."));
}

void finalize_pair_params(PairParams& p, const Material& a, const Material& b) {
  derive_pair_params(p, a.youngs_modulus, a.poisson, b.youngs_modulus, b.poisson);
}

MaterialTable build_material_table(const config::Config& cfg) {
  MaterialTable table;
  for (const std::string& name : cfg.instances("material")) {
    const std::string s = "material." + name;
    Material m;
    m.name = name;
    m.density = positive(cfg, s, "density");
    if (cfg.has(s, "youngs_modulus")) m.youngs_modulus = positive(cfg, s, "youngs_modulus");
    m.poisson = cfg.real(s, "poisson");
    table.materials.push_back(m);
  }
  const int n = table.count();
  table.pairs.assign(static_cast<std::size_t>(n) * n, PairParams{});

  std::map<std::pair<int, int>, std::string> seen; // (min, max) -> section that set it
  for (const std::string& inst : cfg.instances("contact")) {
    const std::string s = "contact." + inst;
    const std::string at = section_where(cfg, s) + ": [" + s + "]";
    const auto dot = inst.find('.');
    if (dot == std::string::npos) throw InputError(at + ": expected [contact.MATERIAL.MATERIAL]");
    const int a = table.index(inst.substr(0, dot), at);
    const int b = table.index(inst.substr(dot + 1), at);
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    if (const auto it = seen.find(key); it != seen.end())
      throw InputError(at + " sets the same material pair as [" + it->second +
                       "] (each pair once: [contact.A.B] also serves B-A)");
    seen.emplace(key, s);

    PairParams p;
    p.normal = pick<NormalLaw>(cfg, s, "normal",
                               {{"linear", NormalLaw::Linear}, {"hertz", NormalLaw::Hertz}});
    p.tangential = pick<TangentialLaw>(cfg, s, "tangential",
                                       {{"slider", TangentialLaw::Slider},
                                        {"history", TangentialLaw::History},
                                        {"microslip", TangentialLaw::MicroSlip}});
    p.rolling = pick<RollingLaw>(cfg, s, "rolling",
                                 {{"none", RollingLaw::None},
                                  {"constant", RollingLaw::ConstantTorque},
                                  {"elastic_plastic", RollingLaw::ElasticPlastic}});
    p.cohesion = pick<CohesionLaw>(cfg, s, "cohesion",
                                   {{"none", CohesionLaw::None},
                                    {"sjkr", CohesionLaw::Sjkr},
                                    {"pulloff", CohesionLaw::PullOff}});
    p.restitution = cfg.real(s, "restitution");
    p.friction = cfg.real(s, "friction");
    p.v_max = positive(cfg, s, "v_max");
    p.delta_max_ratio = positive(cfg, s, "delta_max_ratio");
    p.kn_fixed = cfg.real(s, "kn");
    p.kt_ratio = cfg.real(s, "kt_ratio");
    p.gt_ratio = cfg.real(s, "gt_ratio");
    p.rolling_friction = cfg.real(s, "rolling_friction");
    p.rolling_stiffness_factor = cfg.real(s, "rolling_stiffness_factor");
    p.rolling_damping_ratio = cfg.real(s, "rolling_damping_ratio");
    p.cohesion_energy_density = cfg.real(s, "cohesion_energy_density");
    p.work_of_adhesion = cfg.real(s, "work_of_adhesion");
    p.pulloff_coefficient = cfg.real(s, "pulloff_coefficient");

    const Material& ma = table.materials[a];
    const Material& mb = table.materials[b];
    if (p.normal == NormalLaw::Hertz) {
      for (const Material* m : {&ma, &mb})
        if (!(m->youngs_modulus > 0.0))
          throw InputError(at + " normal = hertz needs youngs_modulus in [material." + m->name +
                           "]");
    }
    finalize_pair_params(p, ma, mb);
    p.defined = true;
    table.pairs[static_cast<std::size_t>(a) * n + b] = p;
    table.pairs[static_cast<std::size_t>(b) * n + a] = p;
  }
  return table;
}

} // namespace pstac::dem
