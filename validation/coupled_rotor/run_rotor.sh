#!/usr/bin/env bash
# Runs the torque-driven rotor (config/coupled/torque-driven-rotor.ini) on 2 ranks with cells of
# 1 mm, and with `refined` also of 2/3 mm (the time step scaled with the viscous limit, h^2),
# the first 0.1 s on 1, 2 and 4 ranks, then checks them (check_rotor.py).
# Usage: run_rotor.sh PSTAC_EXE SOURCE_DIR WORK_DIR [refined]
set -euo pipefail
pstac=$1 src=$2 work=$3 refined=${4:-}
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
ini=$src/config/coupled/torque-driven-rotor.ini
rm -rf "$work"
mkdir -p "$work"
"$mpiexec" --oversubscribe -n 2 "$pstac" "$ini" -q --set output.dir="$work/h1mm"
runs=("$work/h1mm")
# Rank independence: the first 0.1 s on 1, 2 and 4 ranks.
for n in 1 2 4; do
  "$mpiexec" --oversubscribe -n $n "$pstac" "$ini" -q --set output.dir="$work/ranks$n" \
    --set simulation.duration=0.1s --set output.timeseries_interval=0.01s
done
if [[ $refined == refined ]]; then
  "$mpiexec" --oversubscribe -n 2 "$pstac" "$ini" -q --set output.dir="$work/h0.667mm" \
    --set grid.cells_x=72 --set grid.cells_y=72 --set grid.cells_z=3 \
    --set simulation.timestep=0.35ms
  runs+=("$work/h0.667mm")
fi
PSTAC_ROTOR_RANKS="$work/ranks1 $work/ranks2 $work/ranks4" \
  "$py" "$src/validation/coupled_rotor/check_rotor.py" "$work/torque-driven-rotor.png" "${runs[@]}"
