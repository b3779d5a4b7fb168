#!/usr/bin/env bash
# The farm study on 2 ranks: a full-factorial impact design tabulated and resumed, a Latin
# hypercube that puts one point in every stratum, a point that fails (retried once, reported,
# its directory absent), and a pile farm killed mid-way and restarted (no point lost, none run
# twice).
# Usage: check_farm.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail=0
check() { if eval "$2"; then echo "PASS  $1"; else echo "FAIL  $1"; fail=1; fi; }
run2() { "$mpiexec" --oversubscribe -n 2 "$exe" "$@"; }

avatar="$src/config/diagnose/impacts/avatar-impact.ini"
cat >impacts.ini <<INI
[run]
scenario = farm
[farm]
base = $avatar
[design]
type = full_factorial
[factor.friction]
key = contact.alumina.plate.friction
levels = 0.1, 0.2
[factor.angle]
key = impact.angle
levels = 10deg, 30deg, 50deg
[output]
dir = impacts
INI
"$exe" impacts.ini --check >check.log 2>&1
check "--check lists the 6 points" "[[ \$(grep -c '^  point ' check.log) == 6 ]] && [[ ! -e impacts ]]"
run2 impacts.ini >impacts.log 2>&1
check "impact farm exits 0" "[[ \$? == 0 ]]"
run2 impacts.ini >again.log 2>&1
"$py" - <<'PY' || fail=1
import csv, json, math
rows = list(csv.DictReader(open("impacts/results.csv")))
ok = len(rows) == 6 and all(r["status"] == "ok" for r in rows)
print(("PASS" if ok else "FAIL") + f"  results.csv: {len(rows)} rows, all ok")
# The last factor varies fastest; the angle column is in SI (rad).
angles = [float(r["angle [rad]"]) for r in rows]
want = [math.radians(a) for a in (10, 30, 50)] * 2
ok2 = all(abs(a - b) < 1e-9 for a, b in zip(angles, want))
print(("PASS" if ok2 else "FAIL") + f"  factor order and SI values: {angles}")
# Friction changes the tangential restitution at 50 deg (the sphere slides at mu = 0.1, rolls
# at 0.2), not at 10 deg (it rolls at both): the outputs are the runs' own.
et = [float(r["tangential_restitution"]) for r in rows]
ok3 = abs(et[2] - et[5]) > 0.05 and abs(et[0] - et[3]) < 0.01
print(("PASS" if ok3 else "FAIL") + "  outputs differ with the factor")
j = json.load(open("impacts/farm.json"))
ok4 = j["runs"] == 0 and j["from_log_or_cache"] == 6
print(("PASS" if ok4 else "FAIL") + f"  rerun: {j['runs']} runs, {j['from_log_or_cache']} from the log")
raise SystemExit(0 if ok and ok2 and ok3 and ok4 else 1)
PY

cat >lhs.ini <<INI
[run]
scenario = farm
[farm]
base = $avatar
[design]
type = lhs
points = 8
seed = 3
[factor.speed]
key = impact.speed
range = 1m/s, 5m/s
[factor.angle]
key = impact.angle
range = 5deg, 45deg
[output]
dir = lhs
INI
run2 lhs.ini >lhs.log 2>&1
check "lhs farm exits 0" "[[ \$? == 0 ]]"
"$py" - <<'PY' || fail=1
import csv
rows = list(csv.DictReader(open("lhs/results.csv")))
s = sorted(int((float(r["speed [m/s]"]) - 1.0) / 4.0 * 8) for r in rows)
ok = s == list(range(8)) and all(r["status"] == "ok" for r in rows)
print(("PASS" if ok else "FAIL") + f"  lhs: one speed in each of 8 strata: {s}")
raise SystemExit(0 if ok else 1)
PY

# A point whose set-up fails (its pour region lies above the domain): retried once, reported,
# no directory; the other point runs.
cat >failing.ini <<INI
[run]
scenario = farm
[farm]
base = $src/config/farm/pile-small.ini
[factor.count]
key = insert.pour.count
levels = 20
[factor.duration]
key = simulation.duration
levels = 0.05s
[factor.base]
key = insert.pour.base
levels = 0, 0, 8mm; 0, 0, 100mm
[output]
dir = failing
INI
run2 failing.ini >failing.log 2>&1
rc=$?
check "a failing point gives exit 3" "[[ $rc == 3 ]]"
check "the failure is retried once" "grep -q 'failed, trying again' failing.log"
check "the failed point has no run directory" "[[ -d failing/runs/point-0001 && ! -e failing/runs/point-0002 ]]"
check "results.csv reports it failed" "grep -q ',failed,' failing/results.csv && grep -q ',ok,' failing/results.csv"

# Kill and restart: a 6-point pile farm is killed once the first point is complete.
sed -e "s|^base = farm/pile-small.ini|base = $src/config/farm/pile-small.ini|" \
    -e "s|^dir = results/farm-pile|dir = killed|" "$src/config/farm-pile.ini" >killed.ini
run2 killed.ini >killed1.log 2>&1 &
launcher=$!
for _ in $(seq 1200); do
  [[ -d killed/runs/point-0001 ]] && break
  sleep 0.1
done
kill -KILL $(pgrep -f -- "$exe killed.ini" ) 2>/dev/null
wait $launcher 2>/dev/null
first=$(grep -c $'\tok\t' killed/runs.tsv 2>/dev/null || echo 0)
run2 killed.ini >killed2.log 2>&1
check "restarted farm exits 0" "[[ \$? == 0 ]]"
"$py" - "$first" <<'PY' || fail=1
import csv, json, sys
first = int(sys.argv[1])
rows = list(csv.DictReader(open("killed/results.csv")))
j = json.load(open("killed/farm.json"))
oks = [l for l in open("killed/runs.tsv") if "\tok\t" in l]
keys = [l.split("\t")[0] for l in oks]
ok = (len(rows) == 6 and all(r["status"] == "ok" for r in rows) and first >= 1 and
      j["from_log_or_cache"] == first and j["runs"] == 6 - first and len(set(keys)) == len(keys))
print(("PASS" if ok else "FAIL") + f"  kill after {first} point(s): restart ran {j['runs']}, "
      f"took {j['from_log_or_cache']} from the log, {len(rows)} rows, {len(keys)} ok log lines")
raise SystemExit(0 if ok else 1)
PY
exit $fail
