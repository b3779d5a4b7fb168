#!/usr/bin/env bash
# Runs the glass-bead calibration study on 2 ranks and checks it (check_calibration.py).
# Usage: run_calibration.sh PSTAC_EXE SOURCE_DIR WORK_DIR ve1|ve2|reduced|full
set -euo pipefail
pstac=$1 src=$2 work=$3 size=$4
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
# reduced: the config as shipped (2000-bead VEs, both stages and the coupled step), with 8
# replicates per trial set here too so that the test does not follow edits of the config: one
# run's angle scatters by 1-2.5 deg between realizations; 3-replicate means by up to 2 deg,
# which failed 1 of 4 realizations, see docs/calibration.md). 64-72 runs, 5-8 min on 2 idle
# cores: label long.
# ve1 and ve2 (the default test run): the same beds and replicates, one stage each, so that each
# test is about 4 and 2 minutes and together about two thirds of the two-stage study:
#   ve1: mu_pp from VE1 in the bracket [0.3, 0.8] (above about 0.78 the reduced VE1 angle is on a
#        plateau of 26.4-27.1 deg, where the config's [0.3, 1.5] spends 3 of its 7 trials), with
#        mu_pv fixed (stage 2 not run);
#   ve2: mu_pv from VE2 with mu_pp fixed at 0.61, the middle of the 0.59-0.62 that the two-stage
#        study found in its realizations (docs/calibration.md).
# full: the thesis' 8000-bead beds, three replicates per trial (label long).
# Round-off probe of the test's reliability (not used by ctest): PSTAC_CAL_TIMESTEP_FRACTION
# (copies of the VE configs with that time-step fraction). PSTAC_CAL_RANKS (default 2) sets the
# rank count (1 rank reproduces the 2-rank angles to 6 digits: no independent realization).
ranks=${PSTAC_CAL_RANKS:-2}
args=(--set output.dir=study)
case $size in
reduced) args+=(--set calibrate.replicates=8) ;;
ve1) args+=(--set calibrate.replicates=8 --set calibrate.mu_pp_hi=0.8 --set calibrate.mu_pv=1.5) ;;
ve2) args+=(--set calibrate.replicates=8 --set calibrate.mu_pp=0.61) ;;
full)
  # The thesis' 8000-bead beds, three replicates per trial.
  args+=(--set calibrate.ve1="$src/config/calibration/glass-ve1.ini"
         --set calibrate.ve2="$src/config/calibration/glass-ve2.ini"
         --set calibrate.replicates=3 --set calibrate.max_evaluations=10) ;;
*) echo "run_calibration.sh: unknown size '$size'" >&2; exit 2 ;;
esac
if [[ -n ${PSTAC_CAL_TIMESTEP_FRACTION:-} ]]; then
  for ve in 1 2; do
    sed -e "s|^include = \.\./|include = $src/config/|" \
        -e "s|^timestep_fraction = .*|timestep_fraction = $PSTAC_CAL_TIMESTEP_FRACTION|" \
        "$src/config/calibration/glass-ve$ve-small.ini" > "ve$ve.ini"
    args+=(--set calibrate.ve$ve="$work/ve$ve.ini")
  done
fi
status=0
"$mpiexec" --oversubscribe -n "$ranks" "$pstac" "$src/config/calibrate-glass-beads.ini" "${args[@]}" \
  || status=$?
echo "study exit status: $status (0: converged, 3: not converged)"
"$py" "$src/validation/calibration/check_calibration.py" study "$pstac"
