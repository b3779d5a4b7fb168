#!/usr/bin/env bash
# End-to-end: a short quickstart pile on 2 ranks must leave a complete run directory whose
# XDMF/HDF5 snapshots read back, whose effective config.ini validates again, and whose
# summary and time series hold the expected fields.
# Usage: check_pile_run.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
timeout 300 "$mpiexec" --oversubscribe -n 2 "$pstac" "$src/config/quickstart.ini" --quiet \
  --set simulation.duration=0.06s --set output.dir=run --set output.snapshot_interval=0.02s \
  --set insert.pour.count=200

fail() { echo "FAIL  $*"; exit 1; }
for f in config.ini provenance.json timeseries.csv summary.json particles.xdmf; do
  [[ -s run/$f ]] || fail "run/$f missing or empty"
done
ls run/*.partial run/*.tmp* >/dev/null 2>&1 && fail "temporary files left behind"
# The XDMF read-back needs h5py (scripts/setup installs it); a machine without it (the GPU
# machine) runs every other check and reports the test as skipped (exit 77).
skipped=0
if "$py" -c "import h5py" 2>/dev/null; then
  "$py" "$src/scripts/xdmf_check.py" run/particles.xdmf || fail "particles.xdmf does not read back"
else
  echo "SKIP  XDMF/HDF5 read-back: $py has no h5py"
  skipped=1
fi
"$pstac" run/config.ini --check >/dev/null || fail "the effective config.ini does not validate"
"$py" - <<'PY' || fail "summary/time series content"
import json, csv
s = json.load(open("run/summary.json"))
assert s["scenario"] == "pile" and s["ranks"] == 2, s
assert 0 < s["particles"] <= 200, s["particles"]
assert "repose" in s and s["time_step_s"] > 0
# 200 particles at 2000/s take 0.1 s to pour: at 0.06 s the pile is not a pile yet.
assert s["repose"]["pour_finished"] is False and s["repose"]["valid"] is False, s["repose"]
rows = list(csv.reader(open("run/timeseries.csv")))
assert rows[0][0] == "time [s]" and rows[0][2] == "kinetic_energy [J]", rows[0]
assert len(rows) > 5
p = json.load(open("run/provenance.json"))
assert p["mpi"]["ranks"] == 2 and p["backend"] == "cpu", p["mpi"]
assert "\x00" not in p["mpi"]["library_version"], "NUL in the MPI version string"
print("PASS  pile run directory complete:", s["particles"], "particles,", len(rows) - 1, "rows")
PY
[[ $skipped -eq 0 ]] || exit 77
