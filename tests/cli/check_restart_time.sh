#!/usr/bin/env bash
# A restart with another time step must end at the requested time: the quickstart pile runs to
# 0.02 s, then restarts from its checkpoint with half the time step to t = 0.04 s (before the
# fix it ran to 0.05 s: the end step was counted at the new step from the old step count).
# usage: check_restart_time.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
exe=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
"$exe" -q "$src/config/quickstart.ini" --set simulation.duration=0.02s --set output.dir="$work/a"
"$exe" -q "$src/config/quickstart.ini" --set simulation.duration=0.04s \
  --set simulation.timestep_fraction=0.01 --set restart.from="$work/a/checkpoint.h5" \
  --set output.dir="$work/b"
/usr/bin/python3 - "$work/a/summary.json" "$work/b/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
t, dt = b["simulated_time_s"], b["time_step_s"]
checks = [
    ("the first run ends at 0.02 s", abs(a["simulated_time_s"] - 0.02) <= a["time_step_s"]),
    ("the restart has half the step", abs(dt / a["time_step_s"] - 0.5) < 1e-9),
    (f"the restart ends at 0.04 s (t = {t:.6g} s, dt = {dt:.3g} s)", 0.04 - 1e-12 <= t <= 0.04 + dt),
]
for name, ok in checks:
    print(("PASS" if ok else "FAIL") + "  restart time: " + name)
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
