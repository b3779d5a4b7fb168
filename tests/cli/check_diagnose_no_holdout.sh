#!/usr/bin/env bash
# With nothing held out (holdout = 0) the diagnosis must not name a cause: on the impact
# example's data it answers "cannot decide", lists tangential compliance (the hidden effect)
# among the candidates that meet the data, the avatar alone does not, and no extended avatar
# is written.
# usage: check_diagnose_no_holdout.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
ex=$src/config/diagnose/impacts
rm -rf "$work" && mkdir -p "$work"
"$mpiexec" --oversubscribe -n 2 "$exe" "$ex/diagnose.ini" --set diagnose.holdout=0 \
  --set output.dir="$work/diagnosis"
/usr/bin/python3 - "$work/diagnosis" <<'PY'
import json, os, sys
d = json.load(open(os.path.join(sys.argv[1], "diagnosis.json")))
meets = {e["candidate"]: e["meets_data"] for e in d.get("explanations", [])}
checks = [
    ("answer is cannot_decide", d["answer"] == "cannot_decide" and d.get("cause") is None),
    ("nothing held out", d["points"]["held_out"] == 0),
    ("the avatar alone misfits", d["misfit"]["significant"]),
    ("tangential_compliance meets the data", meets.get("tangential_compliance") is True),
    ("no extended avatar", not os.path.exists(os.path.join(sys.argv[1], "extended-avatar.ini"))),
]
for name, ok in checks:
    print(("PASS" if ok else "FAIL") + "  no-holdout diagnosis: " + name)
print("summary:", d["summary"])
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
