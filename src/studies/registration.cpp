#include "studies/registration.hpp"

#include "scenarios/registry.hpp"
#include "studies/calibration.hpp"
#include "studies/diagnosis.hpp"
#include "studies/farm.hpp"
#include "studies/fill_height.hpp"
#include "studies/predict.hpp"
#include "studies/rock_calibration.hpp"
#include "studies/synthesize.hpp"
#include "studies/train.hpp"

namespace pstac::studies {

void register_studies() {
  // Studies run the scenarios in-process; they have no outputs of their own for other studies.
  scenarios::add_scenario(
      {"calibrate", "study: mu_pp (VE1), mu_pv (VE2) and V_max (rheometer) of a virtual avatar",
       &calibration_schema, &calibration_run});
  scenarios::add_scenario({"calibrate_rock",
                           "study: the bond strength of a rock avatar for a target point load "
                           "(or sigma_c), at fixed stiffness",
                           &rock_calibration_schema, &rock_calibration_run});
  scenarios::add_scenario(
      {"fill_height", "study: rheometer at several fill heights, dE/dh line fits and N-RMS errors",
       &fill_height_schema, &fill_height_run});
  scenarios::add_scenario({"synthesize",
                           "study: measured-format data from a scenario run at planned "
                           "conditions, with a hidden model and noise (for tests and designs)",
                           &synthesize_schema, &synthesize_run});
  scenarios::add_scenario({"diagnose",
                           "study: what the model gets wrong against measured data; screens, "
                           "fits and selects model extensions on held-out data",
                           &diagnosis_schema, &diagnosis_run});
  scenarios::add_scenario({"farm",
                           "study: a design of simulations (full factorial, Latin hypercube, "
                           "Sobol) over a base config, run by groups of ranks into one table",
                           &farm_schema,
                           &farm_run,
                           {},
                           nullptr,
                           &farm_check});
  scenarios::add_scenario({"train",
                           "study: a surrogate network (thesis table 7.4) fitted to a results "
                           "table, trained data-parallel over the ranks",
                           &train_schema, &train_run});
  scenarios::add_scenario({"predict", "study: a trained surrogate evaluated at new inputs",
                           &predict_schema, &predict_run});
}

} // namespace pstac::studies
