#!/usr/bin/env bash
# Runs config/calibrate-vmax-twin.ini on 2 ranks; PASS when the V_max stage converged with the
# flow energy of its accepted trial (from trials.csv) within the study's tolerance of the twin's.
# Usage: run_vmax_twin.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
"$mpiexec" --oversubscribe -n 2 "$pstac" "$src/config/calibrate-vmax-twin.ini" \
  --set output.dir=study || true
"$py" - <<'PY'
import csv, json, math
s = json.load(open("study/calibration.json"))
st = s["stages"]["v_max"]
rows = [r for r in csv.DictReader(open("study/trials.csv")) if r["stage"] == "vmax"
        and math.isclose(float(r["v_max [m/s]"]), st["value"], rel_tol=1e-5)]
sim, meas = float(rows[0]["response"]), float(rows[0]["response_spread"])
err = sim / meas - 1.0
ok = st["converged"] and abs(err) <= st["tolerance"]
print(("PASS" if ok else "FAIL"), f" V_max = {st['value']*1e3:.3f} mm/s (twin made at 20 mm/s): "
      f"flow energy {sim*1e3:.4g} mJ vs twin {meas*1e3:.4g} mJ, misfit {100*err:+.2f} %, "
      f"tolerance {100*st['tolerance']:.0f} % ({st['evaluations']} trials)")
raise SystemExit(0 if ok else 1)
PY
