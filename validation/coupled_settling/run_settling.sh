#!/usr/bin/env bash
# Runs the settling sphere (config/coupled/settling-sphere.ini) on 2 ranks two-way and one-way,
# and two-way on 1 and 4 ranks (the coupling's rank independence), then checks them
# (check_settling.py). Usage: run_settling.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
ini=$src/config/coupled/settling-sphere.ini
rm -rf "$work"
mkdir -p "$work"
"$mpiexec" --oversubscribe -n 2 "$pstac" "$ini" -q --set output.dir="$work/two-way"
"$mpiexec" --oversubscribe -n 2 "$pstac" "$ini" -q --set output.dir="$work/one-way" \
  --set coupling.two_way=off
"$mpiexec" --oversubscribe -n 1 "$pstac" "$ini" -q --set output.dir="$work/two-way-1rank"
"$mpiexec" --oversubscribe -n 4 "$pstac" "$ini" -q --set output.dir="$work/two-way-4ranks"
"$py" "$src/validation/coupled_settling/check_settling.py" "$work" "$work/settling-sphere.png"
