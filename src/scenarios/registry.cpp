#include "scenarios/registry.hpp"

#include "scenarios/drilling.hpp"
#include "scenarios/impact.hpp"
#include "scenarios/pile.hpp"
#include "scenarios/point_load.hpp"
#include "scenarios/rheometer.hpp"
#include "scenarios/spreading.hpp"

#include <limits>

namespace pstac::scenarios {

namespace {

using config::Dim;

const std::vector<OutputSpec>& pile_outputs() {
  static const std::vector<OutputSpec> list = {
      {"repose_angle", Dim::Angle, "angle of repose, mean of the sector fits"},
      {"repose_spread", Dim::Angle, "spread of the sector angles"},
      {"pile_height", Dim::Length, "apex height above the base"},
      {"pile_mass", Dim::Mass,
       "mass of the pile (settled particles above the base): what a fixed-base test weighs"},
      {"pile_particles", Dim::None, "number of particles in the pile"},
  };
  return list;
}

Outputs pile_measure(const config::Config& cfg, const RunContext& ctx) {
  const PileOutcome o = pile_experiment(cfg, ctx);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double deg = 3.14159265358979323846 / 180.0;
  Outputs out;
  out["repose_angle"] = o.repose.valid ? o.repose.angle_deg * deg : nan;
  out["repose_spread"] = o.repose.valid ? o.repose.std_deg * deg : nan;
  out["pile_height"] = o.repose.valid ? o.repose.apex.z - cfg.real("pile", "base_z") : nan;
  out["pile_mass"] = o.pile_mass;
  out["pile_particles"] = o.repose.particles;
  return out;
}

const std::vector<OutputSpec>& rheometer_outputs() {
  static const std::vector<OutputSpec> list = {
      {"flow_energy", Dim::Energy, "total flow energy of the downward test"},
  };
  return list;
}

Outputs rheometer_measure(const config::Config& cfg, const RunContext& ctx) {
  return {{"flow_energy", rheometer_experiment(cfg, ctx).total_energy}};
}

} // namespace

const OutputSpec* ScenarioInfo::output(const std::string& wanted) const {
  for (const auto& o : outputs)
    if (o.name == wanted) return &o;
  return nullptr;
}

namespace {

// The scenarios of this library; studies (a module above this one) are added by the
// application through add_scenario(), so that dependencies point down.
std::vector<ScenarioInfo>& registry() {
  static std::vector<ScenarioInfo> list = {
      {"pile", "particles poured on a plate form a pile; measures the angle of repose",
       &pile_schema, &pile_run, pile_outputs(), &pile_measure, &pile_check},
      {"rheometer", "virtual FT4 rheometer: downward test, blade force, torque and flow energy",
       &rheometer_schema, &rheometer_run, rheometer_outputs(), &rheometer_measure,
       &rheometer_check},
      {"impact", "one sphere hits a plane or a sphere: restitution, spin, rebound angle",
       &impact_schema, &impact_run, impact_outputs(), &impact_measure},
      {"spreading", "a roller or blade spreads a powder layer; measures Ms, thk, Qs, Rq, porosity",
       &spreading_schema, &spreading_run, spreading_outputs(), &spreading_measure,
       &spreading_check},
      {"point_load", "ASTM D5731 point-load test of a bonded core: P, I_s and sigma_c",
       &point_load_schema, &point_load_run, point_load_outputs(), &point_load_measure,
       &point_load_check},
      {"drilling", "a drag bit under a weight on bit drills a bonded core: RoP, torque, MSE",
       &drilling_schema, &drilling_run, drilling_outputs(), &drilling_measure},
  };
  return list;
}

} // namespace

const std::vector<ScenarioInfo>& all() {
  return registry();
}

void add_scenario(ScenarioInfo info) {
  for (auto& s : registry())
    if (s.name == info.name) {
      s = std::move(info);
      return;
    }
  registry().push_back(std::move(info));
}

const ScenarioInfo* find(const std::string& name) {
  for (const auto& s : all())
    if (s.name == name) return &s;
  return nullptr;
}

const config::Schema* schema_of(const std::string& name) {
  const ScenarioInfo* s = find(name);
  return s ? &s->schema() : nullptr;
}

} // namespace pstac::scenarios
