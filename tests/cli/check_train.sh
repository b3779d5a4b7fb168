#!/usr/bin/env bash
# The surrogate studies end to end: `train` on a results table of a known function with
# noise (y = sin(2 a) + b^2), on 1 and 2 ranks (the same model bit for bit), held-out errors
# at the noise level, `predict` at new points, and a table whose finished row lacks an output.
# Usage: check_train.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail=0
"$py" - <<'PY'
import math, random
random.seed(4)
with open("table.csv", "w") as f:
    f.write("point,a [m],b,y [J],status,wall_time [s],run_dir\n")
    for i in range(120):
        a, b = random.uniform(-1, 1), random.uniform(-1, 1)
        y = math.sin(2 * a) + b * b + random.gauss(0, 0.02)
        f.write(f"{i + 1},{a:.10g},{b:.10g},{y:.10g},ok,1,\n")
    f.write("121,0.5,0.5,,failed,1,\n")  # a failed point: not read
PY
cat >train.ini <<INI
[run]
scenario = train
[train]
table = table.csv
inputs = a, b
outputs = y
hidden = 30
epochs = 4000
l2 = 0.001
test_fraction = 0.25
INI
for n in 1 2; do
  "$mpiexec" --oversubscribe -n $n "$exe" train.ini --set output.dir=np$n >np$n.log 2>&1 ||
    { echo "FAIL  train on $n rank(s): $(tail -3 np$n.log)"; fail=1; }
done
"$py" - <<'PY' || fail=1
import json, math
m1, m2 = (json.load(open(f"np{n}/model.json")) for n in (1, 2))
p1, p2 = m1["parameters"], m2["parameters"]
diff = math.sqrt(sum((a - b) ** 2 for a, b in zip(p1, p2)) / sum(a * a for a in p1))
ok1 = len(p1) == len(p2) and p1 == p2
print(("PASS" if ok1 else "FAIL") + f"  1 and 2 ranks train the same model bit for bit (relative difference {diff:.2e})")
t = json.load(open("np2/train.json"))
e = t["test_errors"]["y"]
# The noise is 0.02 on a range of about 2.8 (0.7 %); the network must come close to it.
ok2 = t["test_rows"] == 30 and e["nrms_percent"] < 3.0 and e["r"] > 0.995
print(("PASS" if ok2 else "FAIL") + f"  held-out N-RMS {e['nrms_percent']:.2f} % (R {e['r']:.4f}) on {t['test_rows']} rows; units {m2['input_units']} {m2['output_units']}")
raise SystemExit(0 if ok1 and ok2 else 1)
PY
cat >predict.ini <<INI
[run]
scenario = predict
[predict]
model = np2/model.json
at = a=0.3, b=-0.4; a=-0.7, b=0.1
[output]
dir = pred
INI
"$exe" predict.ini >predict.log 2>&1 || { echo "FAIL  predict: $(tail -2 predict.log)"; fail=1; }
"$py" - <<'PY' || fail=1
import csv, math
rows = list(csv.DictReader(open("pred/predictions.csv")))
err = max(abs(float(r["y"]) - (math.sin(2 * float(r["a"])) + float(r["b"]) ** 2)) for r in rows)
ok = len(rows) == 2 and err < 0.06
print(("PASS" if ok else "FAIL") + f"  predict at 2 new points: largest error {err:.3f} (range 2.8)")
raise SystemExit(0 if ok else 1)
PY
# A finished row without its output: a clear error naming the line.
sed -e '5s/^\([^,]*,[^,]*,[^,]*\),[^,]*,/\1,,/' table.csv >holed.csv
"$exe" train.ini --set train.table=holed.csv --set output.dir=holed >holed.log 2>&1
rc=$?
if [[ $rc != 0 ]] && grep -q "holed.csv:5: column 'y' is empty in a finished row" holed.log; then
  echo "PASS  a finished row without its output: $(grep -o 'holed.csv:5.*' holed.log | head -1)"
else
  echo "FAIL  a finished row without its output: exit $rc, $(tail -2 holed.log)"
  fail=1
fi
exit $fail
