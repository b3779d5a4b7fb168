#!/usr/bin/env bash
# A force-controlled immersed body (issue 19's resolved coupling): the cylinder of
# config/cfd/cylinder-re20.ini in a fluid 1000 times denser and more viscous (Re 20), first
# fixed (its drag F0), then free along x under the fluid's load and an applied force -F0
# (config/cfd/held-cylinder.ini). The fluid's load fed back must hold the body: at the end the
# load balances the push within 1 % of F0 and the body moves at under 1 % of the stream's speed.
# Without the load fed back it would accelerate upstream at F0 / M (0.1 m/s2, 12 m/s by the
# end). About 3.5 minutes (long).
# Usage: check_held_cylinder.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
held=$src/config/cfd/held-cylinder.ini
"$mpiexec" --oversubscribe -n 2 "$exe" "$held" -q --set body.cylinder.motion=fixed \
  --set output.dir=fixed >fixed.log 2>&1 || { echo "FAIL  the fixed cylinder: $(tail -3 fixed.log)"; exit 1; }
f0=$("$py" -c "import csv; r = list(csv.DictReader(open('fixed/timeseries.csv')))[-1]; print(r['cylinder_fx [N]'])")
"$mpiexec" --oversubscribe -n 2 "$exe" "$held" -q --set "body.cylinder.applied_force=-${f0}N" \
  --set output.dir=held >held.log 2>&1 || { echo "FAIL  the held cylinder: $(tail -3 held.log)"; exit 1; }
F0=$f0 "$py" - <<'PY'
import csv, os
f0 = float(os.environ["F0"])
rows = list(csv.DictReader(open("held/timeseries.csv")))
last = rows[-1]
fx, vx, x = float(last["cylinder_fx [N]"]), float(last["cylinder_vx [m/s]"]), float(last["cylinder_x [m]"])
travel = max(abs(float(r["cylinder_x [m]"])) for r in rows)
t = float(last["time [s]"])
print(f"INFO  fixed cylinder's drag F0 {f0:.6g} N; held: at t = {t:.4g} s the fluid's load {fx:.6g} N, "
      f"the body at x = {x:.4g} m (farthest {travel:.3g} m from its start) moving at {vx:.3g} m/s")
ok = True
for good, text in ((abs(fx - f0) <= 0.01 * f0, f"the fluid's load balances the push: {fx - f0:+.3g} N ({(fx - f0) / f0:+.2e} of F0, tolerance 1e-2)"),
                   (abs(vx) <= 0.01, f"the body is held: {vx:+.3g} m/s (tolerance 1 % of the stream's 1 m/s)")):
    ok &= good
    print(("PASS" if good else "FAIL") + "  " + text)
raise SystemExit(0 if ok else 1)
PY
