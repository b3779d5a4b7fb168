#include "scenarios/registry.hpp"

#include "scenarios/impact.hpp"
#include "scenarios/pile.hpp"
#include "scenarios/rheometer.hpp"
#include "studies/calibration.hpp"
#include "studies/diagnosis.hpp"
#include "studies/fill_height.hpp"
#include "studies/synthesize.hpp"

#include <limits>

namespace pstac::scenarios {

namespace {

using config::Dim;

const std::vector<OutputSpec>& pile_outputs() {
  static const std::vector<OutputSpec> list = {
      {"repose_angle", Dim::Angle, "angle of repose, mean of the sector fits"},
      {"repose_spread", Dim::Angle, "spread of the sector angles"},
      {"pile_height", Dim::Length, "apex height above the base"},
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

const std::vector<ScenarioInfo>& all() {
  static const std::vector<ScenarioInfo> list = {
      {"pile", "particles poured on a plate form a pile; measures the angle of repose",
       &pile_schema, &pile_run, pile_outputs(), &pile_measure},
      {"rheometer", "virtual FT4 rheometer: downward test, blade force, torque and flow energy",
       &rheometer_schema, &rheometer_run, rheometer_outputs(), &rheometer_measure},
      {"impact", "one sphere hits a plane or a sphere: restitution, spin, rebound angle",
       &impact_schema, &impact_run, impact_outputs(), &impact_measure},
      // Studies run the scenarios above in-process (src/studies/).
      {"calibrate", "study: mu_pp (VE1), mu_pv (VE2) and V_max (rheometer) of a virtual avatar",
       &studies::calibration_schema, &studies::calibration_run},
      {"fill_height", "study: rheometer at several fill heights, dE/dh line fits and N-RMS errors",
       &studies::fill_height_schema, &studies::fill_height_run},
      {"synthesize",
       "study: measured-format data from a scenario run at planned conditions, "
       "with a hidden model and noise (for tests and designs)",
       &studies::synthesize_schema, &studies::synthesize_run},
      {"diagnose",
       "study: what the model gets wrong against measured data; screens, fits and "
       "selects model extensions on held-out data",
       &studies::diagnosis_schema, &studies::diagnosis_run},
  };
  return list;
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
