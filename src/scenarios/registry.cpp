#include "scenarios/registry.hpp"

#include "scenarios/pile.hpp"
#include "scenarios/rheometer.hpp"
#include "studies/calibration.hpp"
#include "studies/fill_height.hpp"

namespace pstac::scenarios {

const std::vector<ScenarioInfo>& all() {
  static const std::vector<ScenarioInfo> list = {
      {"pile", "particles poured on a plate form a pile; measures the angle of repose",
       &pile_schema, &pile_run},
      {"rheometer", "virtual FT4 rheometer: downward test, blade force, torque and flow energy",
       &rheometer_schema, &rheometer_run},
      // Studies run the scenarios above in-process (src/studies/).
      {"calibrate", "study: mu_pp (VE1), mu_pv (VE2) and V_max (rheometer) of a virtual avatar",
       &studies::calibration_schema, &studies::calibration_run},
      {"fill_height", "study: rheometer at several fill heights, dE/dh line fits and N-RMS errors",
       &studies::fill_height_schema, &studies::fill_height_run},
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
