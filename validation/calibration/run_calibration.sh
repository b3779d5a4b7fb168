#!/usr/bin/env bash
# Runs the glass-bead calibration study on 2 ranks and checks it (check_calibration.py).
# Usage: run_calibration.sh PSTAC_EXE SOURCE_DIR WORK_DIR reduced|full
set -euo pipefail
pstac=$1 src=$2 work=$3 size=$4
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
# The default test run keeps one replicate per trial (its time budget); the config has 2.
args=(--set output.dir=study)
[[ $size == reduced ]] && args+=(--set calibrate.replicates=1)
if [[ $size == full ]]; then
  # The thesis' 8000-bead beds, three replicates per trial.
  args+=(--set calibrate.ve1="$src/config/calibration/glass-ve1.ini"
         --set calibrate.ve2="$src/config/calibration/glass-ve2.ini"
         --set calibrate.replicates=3 --set calibrate.max_evaluations=10)
fi
status=0
"$mpiexec" --oversubscribe -n 2 "$pstac" "$src/config/calibrate-glass-beads.ini" "${args[@]}" \
  || status=$?
echo "study exit status: $status (0: converged, 3: not converged)"
"$py" "$src/validation/calibration/check_calibration.py" study "$pstac"
