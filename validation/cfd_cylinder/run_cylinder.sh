#!/usr/bin/env bash
# Runs one immersed-cylinder case on 2 ranks and checks it (check_cylinder.py).
# Usage: run_cylinder.sh PSTAC_EXE SOURCE_DIR WORK_DIR CONFIG CHECK_ARGS... [-- PSTAC_SETS...]
# CHECK_ARGS are check_cylinder.py's arguments after the run folder (mode first, e.g.
# "steady 20 0.05 0.1"); options after -- go to pstac (e.g. --set grid.cells_x=128).
set -euo pipefail
pstac=$1 src=$2 work=$3 config=$4
shift 4
mode=$1
shift
check=()
while [[ $# -gt 0 && $1 != -- ]]; do check+=("$1"); shift; done
[[ $# -gt 0 ]] && shift
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
"$mpiexec" --oversubscribe -n 2 "$pstac" "$src/config/cfd/$config" -q --set output.dir="$work/run" "$@"
grep -E '"(steps|stopped_by|pressure_iterations_mean|wall_time_s)"' "$work/run/summary.json"
"$py" "$src/validation/cfd_cylinder/check_cylinder.py" "$mode" "$work/run" "${check[@]}" \
  "$work/${config%.ini}.png"
