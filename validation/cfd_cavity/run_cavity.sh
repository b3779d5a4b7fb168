#!/usr/bin/env bash
# Runs the lid-driven cavity on 2 ranks and checks its centre lines against Ghia et al. (1982).
# Usage: run_cavity.sh PSTAC_EXE SOURCE_DIR WORK_DIR RE CELLS MAX_ERROR
set -euo pipefail
pstac=$1 src=$2 work=$3 re=$4 cells=$5 tol=$6
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
"$mpiexec" --oversubscribe -n 2 "$pstac" "$src/config/cfd/cavity-re$re.ini" -q \
  --set output.dir="$work/run" --set grid.cells_x="$cells" --set grid.cells_y="$cells"
grep -E '"(steps|stopped_by|pressure_iterations_mean|final_divergence_m_s|wall_time_s)"' \
  "$work/run/summary.json"
"$py" "$src/validation/cfd_cavity/check_cavity.py" "$work/run" "$re" "$tol" \
  "$work/cavity-re$re-${cells}.png"
