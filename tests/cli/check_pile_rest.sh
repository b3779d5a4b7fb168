#!/usr/bin/env bash
# The pile's rest check ([pile] rest_check_interval): a 1500-bead quickstart pile with a
# tangential spring comes to rest and the run ends there, measured at rest; the same pile with
# the thesis' pure slider creeps (no static friction), so it runs to its duration and is
# reported as not at rest, with a warning.
# Usage: check_pile_rest.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
run() {
  local law=$1
  shift
  "$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/quickstart.ini" \
    --set insert.pour.count=1500 --set insert.pour.rate=3000 --set simulation.duration=2.5s \
    --set pile.rest_check_interval=0.2s --set output.snapshot_interval=0 \
    --set contact.glass.glass.tangential="$law" --set contact.glass.vessel.tangential="$law" \
    --set output.dir="$work/$law" "$@" >"$work/$law.log" 2>&1
}
run history || { echo "FAIL  history run: exit $?"; cat "$work/history.log"; exit 1; }
run slider || { echo "FAIL  slider run: exit $?"; cat "$work/slider.log"; exit 1; }
"$py" - "$work" <<'PY'
import json, sys
work = sys.argv[1]
ok = True
def check(cond, what):
    global ok
    print(("PASS  " if cond else "FAIL  ") + what)
    ok = ok and cond
h = json.load(open(f"{work}/history/summary.json"))["repose"]
s = json.load(open(f"{work}/slider/summary.json"))["repose"]
check(h["at_rest"] is True and h["valid"] is True and h["measured_at_s"] < 2.0,
      f"spring pile at rest at t = {h['measured_at_s']:.3f} s (< 2.5 s duration), "
      f"{h['angle_deg']:.2f} deg, band {h['rest_band_deg']:.3f} deg")
check(h["rest_band_deg"] < 0.2, f"spring pile band {h['rest_band_deg']:.3f} deg < 0.2 deg")
check(s["at_rest"] is False and abs(s["measured_at_s"] - 2.5) < 1e-3 and s["rest_band_deg"] >= 0.2,
      f"slider pile not at rest at the 2.5 s limit (band {s['rest_band_deg']:.3f} deg), "
      f"{s['angle_deg']:.2f} deg")
warned = "had not come to rest" in open(f"{work}/slider.log").read()
check(warned, "slider run warns that the pile had not come to rest")
sys.exit(0 if ok else 1)
PY
