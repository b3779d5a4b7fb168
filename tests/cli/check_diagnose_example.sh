#!/usr/bin/env bash
# The impact diagnosis example runs as documented: the avatar alone, the generator (to a
# scratch file), and the diagnosis on 2 ranks, whose answer must name tangential compliance
# with the hidden compliance 3.5 inside its interval.
# usage: check_diagnose_example.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
ex=$src/config/diagnose/impacts
rm -rf "$work" && mkdir -p "$work"
"$exe" "$ex/avatar-impact.ini" --set output.dir="$work/impact"
"$exe" "$ex/synthesize.ini" --set synthesize.measured="$work/measured.csv" \
  --set synthesize.truth="$work/truth.json" --set output.dir="$work/synth"
cmp <(grep -v '^#' "$work/measured.csv") <(grep -v '^#' "$ex/measured-impacts.csv") ||
  { echo "FAIL: the generator no longer reproduces the committed example data"; exit 1; }
"$mpiexec" --oversubscribe -n 2 "$exe" "$ex/diagnose.ini" --set output.dir="$work/diagnosis"
/usr/bin/python3 - "$work/diagnosis/diagnosis.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
fit = next((c["fit"] for c in d["candidates"] if c["name"] == d.get("cause")), {})
lo, hi = fit.get("interval", [0, 0])
ok = d["answer"] == "named" and d["cause"] == "tangential_compliance" and lo <= 3.5 <= hi
print(("PASS" if ok else "FAIL") + f"  diagnose example: answer={d['answer']} cause={d.get('cause')} "
      f"strength={fit.get('strength')} interval=[{lo}, {hi}] truth=3.5")
sys.exit(0 if ok else 1)
PY
