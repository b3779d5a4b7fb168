// Scenario "impact": a single-particle oblique impact, the cheapest virtual experiment.
//
// A sphere of the particle material hits a rigid plane, a fixed sphere or a free sphere (at
// rest) at speed v, incident angle θ from the contact normal and initial spin ω0, and is
// stepped with the solver's contact law (dem::integrate_impact) until it leaves. The outputs
// are those of the Chung & Ooi (2011) benchmark, in the frame of the normal at first touch n
// and the incident tangent t (velocities relative to the target):
//   normal_restitution            e_n  = -v_n'/v_n of the centres
//   tangential_restitution        e_t  = v_t'/v_t of the centres (NaN when v_t = 0)
//   contact_tangential_restitution      the same for the contact point (NaN when it is 0)
//   spin                          ω', Chung & Ooi's sign: the contact point moves at v_t + R ω
//   rebound_angle                 atan(contact-point tangential / normal speed after), rad
// plus contact_time, peak_force and separated (1, or 0 when the pair stuck together).
#include "scenarios/impact.hpp"

#include "core/config/schema_keys.hpp"
#include "core/error.hpp"
#include "dem/contact/pair_geometry.hpp"
#include "dem/materials.hpp"
#include "dem/sphere.hpp"
#include "dem/two_body_impact.hpp"
#include "io/atomic_file.hpp"
#include "io/provenance.hpp"
#include "io/run_directory.hpp"
#include "io/summary_json.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace pstac::scenarios {

namespace {

using config::Dim;
using config::Type;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

config::Schema make_schema() {
  config::Schema s;
  s.scenario = "impact";
  s.help = "One sphere hits a plane or a second sphere; restitution, spin and rebound angle.";
  dem::add_material_schema(s);
  auto& im = s.section("impact");
  im.help = "The impact: bodies, incident speed, angle from the normal and spin (Chung & Ooi "
            "2011 quantities; see README).";
  im.keys = {
      config::required(config::key("particle_material", Type::String, Dim::None, "",
                                   "[material.NAME] of the incident sphere.")),
      config::required(config::key("target_material", Type::String, Dim::None, "",
                                   "[material.NAME] of the plane or target sphere.")),
      config::choice("target", {"plane", "sphere_fixed", "sphere_free"}, "plane",
                     "What the sphere hits: a rigid plane, a sphere held fixed, or a free sphere "
                     "at rest."),
      config::required(
          config::key("radius", Type::Real, Dim::Length, "", "Radius of the incident sphere.", 0)),
      config::key("target_radius", Type::Real, Dim::Length, "0",
                  "Radius of the target sphere (0: the incident radius).", 0),
      config::required(
          config::key("speed", Type::Real, Dim::Velocity, "", "Incident speed |v| (> 0).", 0)),
      config::key("angle", Type::Real, Dim::Angle, "0",
                  "Incident angle from the contact normal (0: head on), below 90 deg.", 0, 1.5706),
      config::key("spin", Type::Real, Dim::AngularVelocity, "0",
                  "Initial spin about the axis normal to the plane of incidence, Chung & Ooi's "
                  "sign (the contact point moves at v_t + R spin)."),
      config::key("rotation", Type::Bool, Dim::None, "on",
                  "Integrate the spins (off: translation only, the thesis model)."),
      config::key("steps_per_contact", Type::Integer, Dim::None, "2000",
                  "Time step: this fraction of the undamped contact time at the normal speed.", 20,
                  1e8),
      config::key("max_contact_times", Type::Real, Dim::None, "20",
                  "Stop after this many undamped contact times if the pair has not separated.", 2,
                  1e6),
  };
  auto& out = s.section("output");
  out.help = "Where `pstac` writes summary.json (studies write nothing per impact).";
  out.keys = {config::key("dir", Type::String, Dim::None, "results/impact", "Run directory.")};
  return s;
}

// Everything one impact needs, read from the config.
struct ImpactSetup {
  dem::PairParams pair;
  dem::ImpactBody i, j;
  dem::ImpactSettings settings;
  Vec3 t_hat; // incident tangent (+x)
  double v_n, v_t, w0;
};

ImpactSetup setup_impact(const config::Config& cfg) {
  const dem::MaterialTable table = dem::build_material_table(cfg);
  const std::string where = cfg.source_file() + ": [impact]";
  const int a =
      table.index(cfg.string("impact", "particle_material"), where + " particle_material");
  const int b = table.index(cfg.string("impact", "target_material"), where + " target_material");
  ImpactSetup st;
  st.pair = table.pair(a, b);
  if (!st.pair.defined)
    throw InputError(where + ": no [contact." + table.materials[a].name + "." +
                     table.materials[b].name + "] section for the impact's pair");
  const std::string target = cfg.string("impact", "target");
  const double r = cfg.real("impact", "radius");
  if (!(r > 0.0)) throw InputError(where + " radius must be > 0");
  const double speed = cfg.real("impact", "speed");
  if (!(speed > 0.0)) throw InputError(where + " speed must be > 0");
  const double theta = cfg.real("impact", "angle");
  st.v_n = speed * std::cos(theta);
  st.v_t = speed * std::sin(theta);
  st.w0 = cfg.real("impact", "spin");
  st.t_hat = {1.0, 0.0, 0.0};

  st.i.radius = r;
  st.i.mass = dem::sphere_mass(table.materials[a].density, r);
  st.i.v = {st.v_t, 0.0, -st.v_n};
  // Chung & Ooi's ω: contact point (at -r n) moves at v_t + r ω, i.e. ω = -w_y.
  st.i.w = {0.0, -st.w0, 0.0};
  if (target == "plane") {
    st.j.radius = 0.0;
    st.j.mass = 0.0;
    st.j.free = false;
  } else {
    const double rt = cfg.real_or("impact", "target_radius", r);
    st.j.radius = rt;
    st.j.mass = dem::sphere_mass(table.materials[b].density, rt);
    st.j.free = target == "sphere_free";
  }
  if (st.pair.normal == dem::NormalLaw::Hertz && !(st.pair.e_star > 0.0))
    throw InputError(where + ": normal = hertz needs youngs_modulus of both materials");
  const double m_j = st.j.free ? st.j.mass : 0.0;
  const double r_j = st.j.radius;
  const double t_c = dem::undamped_contact_time(st.pair, r, st.i.mass, r_j, m_j, st.v_n);
  st.settings.dt = t_c / static_cast<double>(cfg.integer("impact", "steps_per_contact"));
  st.settings.t_max = cfg.real("impact", "max_contact_times") * t_c;
  st.settings.rotation = cfg.boolean("impact", "rotation");
  // Touch during the first step: the gap is half a step of normal approach. For a sphere the
  // touch point is reached along -v, so that the normal at first touch is +z.
  const double gap = 0.5 * st.v_n * st.settings.dt;
  const Vec3 touch{0.0, 0.0, r + r_j};
  st.i.x = touch - st.i.v * (gap / st.v_n);
  if (r_j <= 0.0) st.i.x = {0.0, 0.0, r + gap};
  return st;
}

Outputs measure_outputs(const ImpactSetup& st, const dem::ImpactTrace& tr) {
  Outputs o;
  const Vec3 n = tr.touched ? tr.n0 : Vec3{0.0, 0.0, 1.0};
  const Vec3 t = st.t_hat;
  const Vec3 v_rel = tr.i.v - tr.j.v;
  const double r_i = st.i.radius, r_j = st.j.radius > 0.0 ? st.j.radius : 0.0;
  // Contact-point velocity of i relative to j's contact point, before and after.
  const Vec3 cp0 = (st.i.v + cross(st.i.w, n * (-r_i))) - (st.j.v + cross(st.j.w, n * r_j));
  const Vec3 cp1 = (tr.i.v + cross(tr.i.w, n * (-r_i))) - (tr.j.v + cross(tr.j.w, n * r_j));
  const double vn0 = -dot(st.i.v - st.j.v, n);
  const double vn1 = dot(v_rel, n);
  o["normal_restitution"] = std::fmax(vn1, 0.0) / vn0;
  const double vt0 = dot(st.i.v - st.j.v, t);
  o["tangential_restitution"] = std::fabs(vt0) > 0.0 ? dot(v_rel, t) / vt0 : kNaN;
  const double cpt0 = dot(cp0, t);
  o["contact_tangential_restitution"] = std::fabs(cpt0) > 0.0 ? dot(cp1, t) / cpt0 : kNaN;
  o["spin"] = -tr.i.w.y;
  o["rebound_angle"] = vn1 > 0.0 ? std::atan(dot(cp1, t) / vn1) : kNaN;
  o["contact_time"] = tr.contact_time;
  o["peak_force"] = tr.force_peak;
  o["separated"] = tr.separated ? 1.0 : 0.0;
  return o;
}

} // namespace

const config::Schema& impact_schema() {
  static const config::Schema schema = make_schema();
  return schema;
}

const std::vector<OutputSpec>& impact_outputs() {
  static const std::vector<OutputSpec> list = {
      {"normal_restitution", Dim::None, "e_n = -v_n'/v_n of the centres"},
      {"tangential_restitution", Dim::None, "e_t = v_t'/v_t of the centres"},
      {"contact_tangential_restitution", Dim::None, "v_t'/v_t of the contact point"},
      {"spin", Dim::AngularVelocity, "final spin, Chung & Ooi sign"},
      {"rebound_angle", Dim::Angle, "contact-point rebound angle atan(v_cp,t'/v_n')"},
      {"contact_time", Dim::Time, "duration of the contact"},
      {"peak_force", Dim::Force, "largest net normal force"},
      {"separated", Dim::None, "1 when the sphere left, 0 when it stuck"},
  };
  return list;
}

Outputs impact_measure(const config::Config& cfg, const RunContext&) {
  const ImpactSetup st = setup_impact(cfg);
  const dem::ImpactTrace tr = dem::integrate_impact(st.pair, st.i, st.j, st.settings);
  return measure_outputs(st, tr);
}

int impact_run(const config::Config& cfg, const RunContext& ctx) {
  const ImpactSetup st = setup_impact(cfg);
  const dem::ImpactTrace tr = dem::integrate_impact(st.pair, st.i, st.j, st.settings);
  const Outputs o = measure_outputs(st, tr);
  io::RunDirectory dir(cfg.string("output", "dir"), ctx.comm);
  if (dir.is_root()) {
    io::write_text_atomic(dir.config_ini(), cfg.effective_ini());
    io::ProvenanceInput prov;
    prov.backend = "cpu";
    prov.command_line = ctx.command_line;
    io::write_json_atomic(dir.provenance_json(), io::make_provenance(prov, ctx.comm));
    io::Summary summary;
    for (const auto& [name, value] : o) summary.set("impact." + name, value);
    summary.set("impact.time_step_s", st.settings.dt);
    summary.set("impact.incident_normal_speed_m_s", st.v_n);
    summary.set("impact.incident_tangential_speed_m_s", st.v_t);
    summary.write(dir.summary_json());
    if (!ctx.nested) {
      std::printf("pstac: impact at %.4g m/s, %.2f deg: e_n = %.4f, e_t = %.4f, spin = %.4g "
                  "rad/s, rebound angle = %.3f deg, contact %.4g s%s\n",
                  std::hypot(st.v_n, st.v_t), std::atan2(st.v_t, st.v_n) * 180.0 / dem::kPi,
                  o.at("normal_restitution"), o.at("tangential_restitution"), o.at("spin"),
                  o.at("rebound_angle") * 180.0 / dem::kPi, o.at("contact_time"),
                  tr.separated ? "" : " (did not separate)");
      std::printf("pstac: results in %s\n", dir.root().c_str());
    }
  }
  return 0;
}

} // namespace pstac::scenarios
