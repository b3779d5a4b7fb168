#!/usr/bin/env bash
# Runs the fluidised bed (config/coupled/fluidised-bed.ini) on 2 ranks at superficial
# velocities below and above the minimum fluidisation velocity (each run settles the same bed
# dry first), then checks them (check_fluidisation.py).
# Usage: run_fluidisation.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
ini=$src/config/coupled/fluidised-bed.ini
rm -rf "$work"
mkdir -p "$work"
for u in 0.25 0.5 2.5 3.5; do
  "$mpiexec" --oversubscribe -n 2 "$pstac" "$ini" -q --set output.dir="$work/u$u" \
    --set "boundary.z_lo_velocity=(0, 0, ${u}mm/s)"
done
"$py" "$src/validation/coupled_fluidisation/check_fluidisation.py" "$work" "$work/fluidised-bed.png"
