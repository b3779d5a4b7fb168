#!/usr/bin/env bash
# The fill-height study end to end on 2 ranks with two tiny fills of the small rheometer: the
# bead counts must scale with the fill, every fill must give a finite line fit, and the N-RMS
# column must hold a number for the lower fill and '-' for the reference (the tallest).
# Usage: check_fill_height.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
cat > fill.ini <<INI
[run]
scenario = fill_height
[fill_height]
rheometer = $src/config/rheometer-glass-beads-small.ini
insert = fill
reference_fill = 5mm
blade_height = 10mm
fills = 0.3, 0.45
[output]
dir = study
INI
timeout 900 "$mpiexec" --oversubscribe -n 2 "$pstac" fill.ini --quiet
"$py" - <<'PY'
import csv, math
rows = list(csv.DictReader(open("study/fill_height.csv")))
ok = len(rows) == 2
print(("PASS" if ok else "FAIL"), " two fills in fill_height.csv")
counts = [int(r["particles"]) for r in rows]
ok_c = counts == [900, 1350]
print(("PASS" if ok_c else "FAIL"), f" bead counts scale with the fill: {counts} (expected [900, 1350])")
fits = [float(r["slope [J/m2]"]) for r in rows] + [float(r["intercept [J/m]"]) for r in rows]
ok_f = all(math.isfinite(v) for v in fits) and all(float(r["slope [J/m2]"]) > 0 for r in rows)
print(("PASS" if ok_f else "FAIL"), f" line fits finite, slopes > 0 (dE/dh grows with depth): {fits}")
n = rows[0]["nrms_vs_tallest [%]"]
ok_n = n != "-" and float(n) >= 0 and rows[1]["nrms_vs_tallest [%]"] == "-"
print(("PASS" if ok_n else "FAIL"), f" N-RMS vs the tallest fill: {n} % (reference: {rows[1]['nrms_vs_tallest [%]']})")
raise SystemExit(0 if (ok and ok_c and ok_f and ok_n) else 1)
PY
