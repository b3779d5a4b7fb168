#!/usr/bin/env bash
# The farm through a real Slurm: scripts/slurm-local starts a one-node cluster (installing
# slurm-wlm and munge if needed), jobs/farm-submit.sh submits a 4-point impact farm as an array
# with a dependent gather, and the gathered results.csv must hold every point, ok. Where the
# cluster cannot start, the test says why and fails (it does not skip).
# Usage: check_farm_slurm.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"
if ! "$src/scripts/slurm-local" >slurm-local.log 2>&1; then
  echo "FAIL  the one-node Slurm cluster did not start:"
  cat slurm-local.log
  exit 1
fi
echo "PASS  $(tail -1 slurm-local.log)"
cat >farm.ini <<INI
[run]
scenario = farm
[farm]
base = $src/config/diagnose/impacts/avatar-impact.ini
[factor.friction]
key = contact.alumina.plate.friction
levels = 0.1, 0.2
[factor.angle]
key = impact.angle
levels = 10deg, 40deg
[output]
dir = $work/farm
INI
out=$(PSTAC_EXE=$exe "$src/jobs/farm-submit.sh" "$work/farm.ini" 1 --time=00:05:00 2>&1)
echo "$out"
ids=$(echo "$out" | grep -oE 'job [0-9]+' | awk '{print $2}' | paste -sd, -)
[[ -n $ids ]] || { echo "FAIL  farm-submit gave no job ids"; exit 1; }
for _ in $(seq 300); do
  [[ -z $(squeue -h -j "$ids" 2>/dev/null) ]] && break
  sleep 1
done
if [[ -n $(squeue -h -j "$ids" 2>/dev/null) ]]; then
  echo "FAIL  jobs $ids still queued or running after 300 s:"
  squeue -j "$ids"
  scancel "${ids//,/ }" 2>/dev/null
  exit 1
fi
/usr/bin/python3 - <<'PY'
import csv, json, sys
try:
    rows = list(csv.DictReader(open("farm/results.csv")))
    j = json.load(open("farm/farm.json"))
except OSError as e:
    print(f"FAIL  no gathered results: {e}")
    sys.exit(1)
ok = (len(rows) == 4 and all(r["status"] == "ok" for r in rows) and j["missing"] == 0 and
      j["runs"] == 0 and j["from_log_or_cache"] == 4)
print(("PASS" if ok else "FAIL") + f"  gathered {len(rows)} points from the array "
      f"({sum(r['status'] == 'ok' for r in rows)} ok, {j['missing']} missing, "
      f"{j['runs']} run by the gather)")
sys.exit(0 if ok else 1)
PY
rc=$?
[[ $rc == 0 ]] || { for f in pstac-farm*.out; do echo "== $f"; tail -5 "$f"; done; exit $rc; }
# From the gathered table to a process map, as scripts/run-design does after a local farm: a
# Gaussian process of the tangential restitution over friction and angle, its map and PNG.
cat >train.ini <<INI
[run]
scenario = train
[train]
table = $work/farm/results.csv
inputs = friction, angle
outputs = tangential_restitution
model = gp
test_fraction = 0
[output]
dir = $work/train
INI
cat >map.ini <<INI
[run]
scenario = predict
[predict]
model = $work/train/model.json
grid = friction 0.1 0.2 11, angle 0.1745 0.6981 11
[output]
dir = $work/map
INI
if "$exe" train.ini >train.log 2>&1 && "$exe" map.ini >map.log 2>&1 &&
  /usr/bin/python3 "$src/scripts/plot_surrogate_map.py" map farm >plot.log 2>&1 &&
  [[ -s map/map_tangential_restitution.png ]]; then
  echo "PASS  the gathered table trains a surrogate and draws its map (map/map_tangential_restitution.png)"
else
  echo "FAIL  table to map: $(tail -2 train.log map.log plot.log)"
  exit 1
fi
