#!/usr/bin/env bash
# The Gaussian-process surrogate and the operator query end to end, on a known function with
# noise (y = sin(2 a) + b^2, z = a + b): `train` with model = gp on two tables (also_tables)
# on 1 and 2 ranks (the same model), held-out error near the noise; `predict` on a grid with
# limits (y < 0.5), the largest z within them, and proposed points on the limit's boundary;
# a farm whose design is those points' table; and the errors for a query without a grid and
# a proposal from a network.
# Usage: check_gp_query.sh PSTAC_EXE SOURCE_DIR WORK_DIR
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
random.seed(8)
head = "point,a,b,y [J],z,status,wall_time [s],run_dir\n"
for name, rows in (("first.csv", range(0, 40)), ("second.csv", range(40, 70))):
    with open(name, "w") as f:
        f.write(head)
        for i in rows:
            a, b = random.uniform(-1, 1), random.uniform(-1, 1)
            y = math.sin(2 * a) + b * b + random.gauss(0, 0.02)
            z = a + b + random.gauss(0, 0.02)
            f.write(f"{i + 1},{a:.10g},{b:.10g},{y:.10g},{z:.10g},ok,1,\n")
PY
cat >train.ini <<INI
[run]
scenario = train
[train]
table = first.csv
also_tables = second.csv
inputs = a, b
outputs = y, z
model = gp
test_fraction = 0.2
INI
for n in 1 2; do
  "$mpiexec" --oversubscribe -n $n "$exe" train.ini --set output.dir=np$n >np$n.log 2>&1 ||
    { echo "FAIL  train gp on $n rank(s): $(tail -3 np$n.log)"; fail=1; }
done
"$py" - <<'PY' || fail=1
import json
m1, m2 = (json.load(open(f"np{n}/model.json")) for n in (1, 2))
ok1 = m1["kind"] == "gp" and m1["processes"] == m2["processes"]
print(("PASS" if ok1 else "FAIL") + "  1 and 2 ranks fit the same processes")
t = json.load(open("np1/train.json"))
e = t["test_errors"]["y"]
# 56 training rows of a smooth function with noise 0.02 (0.7 % of the range 2.8).
ok2 = t["rows"] == 70 and t["test_rows"] == 14 and e["nrms_percent"] < 3.0 and e["r"] > 0.995
print(("PASS" if ok2 else "FAIL") + f"  70 rows from two tables; held-out N-RMS {e['nrms_percent']:.2f} % (R {e['r']:.4f}); length scales {t['processes']['y']['length_scales']}")
raise SystemExit(0 if ok1 and ok2 else 1)
PY
cat >map.ini <<INI
[run]
scenario = predict
[predict]
model = np1/model.json
grid = a -1 1 21, b -1 1 21
[query]
limits = y < 0.5
maximize = z
propose = 4
[output]
dir = map
INI
"$exe" map.ini >map.log 2>&1 || { echo "FAIL  predict with a query: $(tail -3 map.log)"; fail=1; }
"$py" - <<'PY' || fail=1
import csv, json, math
f = lambda a, b: math.sin(2 * a) + b * b
q = json.load(open("map/query.json"))
a, b = q["answer"]["inputs"]["a"], q["answer"]["inputs"]["b"]
# The true best on the grid: the largest a + b with y < 0.5.
best = max(i / 10 - 1 + j / 10 - 1 for i in range(21) for j in range(21) if f(i / 10 - 1, j / 10 - 1) < 0.5)
ok1 = f(a, b) < 0.55 and a + b > best - 0.25 and q["answer"]["probability_within"] >= 0.9
print(("PASS" if ok1 else "FAIL") + f"  the answer a={a:.2f}, b={b:.2f}: y {f(a, b):.3f} (limit 0.5), z {a + b:.2f} (best on the grid {best:.2f}), P {q['answer']['probability_within']:.3f}")
rows = list(csv.DictReader(open("map/predictions.csv")))
ok2 = len(rows) == 441 and {"y_sd", "z_sd", "p_within"} <= set(rows[0])
print(("PASS" if ok2 else "FAIL") + f"  predictions.csv: {len(rows)} grid points with sd and p_within columns")
prop = list(csv.DictReader(open("map/proposed.csv")))
ys = [f(float(r["a"]), float(r["b"])) for r in prop]
ok3 = len(prop) == 4 and all(abs(y - 0.5) < 0.5 for y in ys) and len({(r["a"], r["b"]) for r in prop}) == 4
print(("PASS" if ok3 else "FAIL") + f"  4 proposed points near the boundary y = 0.5: y = {', '.join(f'{y:.2f}' for y in ys)}")
raise SystemExit(0 if ok1 and ok2 and ok3 else 1)
PY
# A farm whose design is a table of points (as proposed.csv): the points run as given.
printf 'point,mu_pp,mu_pv\n1,0.35,0.5\n2,0.55,0.4\n' >points.csv
cat >farm.ini <<INI
[run]
scenario = farm
[farm]
base = $src/config/farm/pile-small.ini
ranks_per_run = 1
[design]
type = table
table = points.csv
[factor.mu_pp]
key = contact.glass.glass.friction
[factor.mu_pv]
key = contact.glass.vessel.friction
[output]
dir = farm
INI
"$mpiexec" --oversubscribe -n 2 "$exe" farm.ini >farm.log 2>&1 ||
  { echo "FAIL  farm of a table design: $(tail -3 farm.log)"; fail=1; }
"$py" - <<'PY' || fail=1
import csv
rows = list(csv.DictReader(open("farm/results.csv")))
got = [(float(r["mu_pp"]), float(r["mu_pv"]), r["status"]) for r in rows]
ok = got == [(0.35, 0.5, "ok"), (0.55, 0.4, "ok")]
print(("PASS" if ok else "FAIL") + f"  a table design ran its 2 points as given: {got}")
raise SystemExit(0 if ok else 1)
PY
# Errors: a query needs the grid; proposals need an uncertainty.
expect_error() { # NAME PATTERN COMMAND...
  local name=$1 pattern=$2
  shift 2
  "$@" >err.log 2>&1
  local rc=$?
  if [[ $rc != 0 ]] && grep -q -- "$pattern" err.log; then
    echo "PASS  $name: $(grep -o -- "$pattern.*" err.log | head -1)"
  else
    echo "FAIL  $name: exit $rc, $(tail -2 err.log)"
    fail=1
  fi
}
expect_error "a query without a grid" "\[query\] needs \[predict\] grid" \
  "$exe" map.ini --set predict.grid= --set "predict.at=a=0, b=0" --set output.dir=e1
cat >train_net.ini <<INI
[run]
scenario = train
[train]
table = first.csv
inputs = a, b
outputs = y, z
hidden = 5
epochs = 50
[output]
dir = net
INI
"$exe" train_net.ini >net.log 2>&1 || { echo "FAIL  network training: $(tail -2 net.log)"; fail=1; }
expect_error "a proposal from a network" "proposing points needs model = gp" \
  "$exe" map.ini --set predict.model=net/model.json --set output.dir=e2
expect_error "a limit on an unknown output" "'w' is not an output of the model" \
  "$exe" map.ini --set "query.limits=w < 1" --set output.dir=e3
exit $fail
