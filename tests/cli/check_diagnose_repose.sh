#!/usr/bin/env bash
# The repose diagnosis example (config/diagnose/repose) with its hidden JKR cohesion: on 2 ranks
# the diagnosis must name cohesion_jkr with the hidden W = 0.05 J/m2 inside its interval, and
# drop rolling resistance at screening (bead size separates them). Label long: 8-20 minutes.
# usage: check_diagnose_repose.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
ex=$src/config/diagnose/repose
rm -rf "$work" && mkdir -p "$work"
"$mpiexec" --oversubscribe -n 2 "$exe" "$ex/diagnose-jkr.ini" --set output.dir="$work/diagnosis"
/usr/bin/python3 - "$work/diagnosis/diagnosis.json" "$ex/truth-jkr.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
truth = json.load(open(sys.argv[2]))
w = float(next(h.split("=")[1] for h in truth["hidden"] if "work_of_adhesion" in h))
cands = {c["name"]: c for c in d["candidates"]}
fit = cands.get("cohesion_jkr", {}).get("fit", {})
lo, hi = fit.get("interval", [0, 0])
checks = [
    ("names cohesion_jkr", d["answer"] == "named" and d["cause"] == "cohesion_jkr"),
    (f"hidden W = {w} inside [{lo:.4g}, {hi:.4g}]", lo <= w <= hi),
    ("rolling resistance dropped at screening",
     not cands["rolling_resistance"]["screen"].get("survived", True)),
]
for name, ok in checks:
    print(("PASS" if ok else "FAIL") + "  repose diagnosis: " + name)
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
