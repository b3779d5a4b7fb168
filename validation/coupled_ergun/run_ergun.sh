#!/usr/bin/env bash
# Runs the fixed bed (config/coupled/fixed-bed.ini) on 2 ranks with the Gidaspow (Ergun) and
# the Di Felice drag laws, then checks them (check_ergun.py).
# Usage: run_ergun.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
ini=$src/config/coupled/fixed-bed.ini
rm -rf "$work"
mkdir -p "$work"
for law in gidaspow di_felice; do
  "$mpiexec" --oversubscribe -n 2 "$pstac" "$ini" -q --set output.dir="$work/$law" \
    --set coupling.drag=$law
done
"$py" "$src/validation/coupled_ergun/check_ergun.py" "$work" "$work/fixed-bed.png"
