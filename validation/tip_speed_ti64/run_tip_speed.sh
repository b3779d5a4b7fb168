#!/usr/bin/env bash
# Runs the reduced Ti-6Al-4V rheometer (config/rheometer-ti64-reduced.ini, thesis-value
# material, NOT a pstac-calibrated avatar) at several tip speeds for several fills (seeds) on
# 2 ranks and checks the direction of the flow energy's change with tip speed
# (check_tip_speed.py). Usage: run_tip_speed.sh PSTAC_EXE SOURCE_DIR WORK_DIR [SPEEDS] [SEEDS]
#   SPEEDS: tip speeds in mm/s (default "100 70 40", cases 2B-2D); SEEDS: fill seeds ("23 24").
# PSTAC_TIP_TIMESTEP_FRACTION (optional) perturbs the round-off of every run.
set -euo pipefail
pstac=$1 src=$2 work=$3 speeds=${4:-100 70 40} seeds=${5:-23 24}
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
extra=()
[[ -n ${PSTAC_TIP_TIMESTEP_FRACTION:-} ]] &&
  extra+=(--set simulation.timestep_fraction="$PSTAC_TIP_TIMESTEP_FRACTION")
for seed in $seeds; do
  for v in $speeds; do
    "$mpiexec" --oversubscribe -n 2 "$pstac" "$src/config/rheometer-ti64-reduced.ini" \
      --set rheometer.tip_speed="${v}mm/s" --set simulation.seed="$seed" \
      --set output.dir="seed$seed-v$v" --set output.progress_interval=0 "${extra[@]}" |
      grep -E "flow energy|error|Error" || true
  done
done
"$py" "$src/validation/tip_speed_ti64/check_tip_speed.py" "$work"
