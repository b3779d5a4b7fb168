// The diagnosis study's configuration: its schema, and its inputs read and checked from a config
// (data sets with their bindings, refitted parameters, catalogue, settings).
#pragma once

#include "core/config/config.hpp"
#include "studies/binding.hpp"
#include "studies/diagnosis_model.hpp"

#include <mpi.h>
#include <string>
#include <vector>

namespace pstac::studies {

config::Schema make_diagnosis_schema();

// Everything the study reads from its config, checked: an InputError names file:line and key.
struct DiagnosisInputs {
  std::vector<BoundData> data;
  std::vector<FitParam> phi;     // avatar parameters refitted with every model
  std::vector<FitParam> probe;   // extra conditions for the separating-measurement probe
  std::vector<Candidate> cands;  // the catalogue
  std::vector<double> fractions; // screening strengths, fractions in (0, 1]
  double alpha = 0.05, confidence = 0.95, confounding = 0.95, gain_sigmas = 2.0,
         bic_decisive = 10.0;
  double holdout = 0.3, probe_extend = 0.5;
  std::string interval = "profile";
  int permutations = 2000, probe_points = 9;
};
DiagnosisInputs read_diagnosis_inputs(const config::Config& cfg, MPI_Comm comm);

} // namespace pstac::studies
