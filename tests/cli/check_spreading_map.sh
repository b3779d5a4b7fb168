#!/usr/bin/env bash
# The small spreading design from one command to process-map PNGs (label long, ~11 minutes on
# 2 cores): scripts/run-design with one active-learning round on
# config/farm-spreading-map.ini, into the work folder; every point ok, the maps and the hybrid
# map drawn, the query answered, the proposed points farmed.
# Usage: check_spreading_map.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$src"
# The three configs with their output folders (and the train/map inputs) moved into $work.
sed -e "s|^base = farm/|base = $src/config/farm/|" -e "s|^dir = .*|dir = $work/farm|" \
  config/farm-spreading-map.ini >"$work/farm.ini"
sed -e "s|^table = .*|table = $work/farm/results.csv|" -e "s|^dir = .*|dir = $work/train|" \
  config/train-spreading-map.ini >"$work/train.ini"
sed -e "s|^model = .*|model = $work/train/model.json|" -e "s|^dir = .*|dir = $work/map|" \
  config/map-spreading.ini >"$work/map.ini"
ROUNDS=1 PSTAC_EXE=$exe scripts/run-design "$work/farm.ini" "$work/train.ini" "$work/map.ini" \
  >"$work/run-design.log" 2>&1 || { echo "FAIL  run-design: $(tail -5 "$work/run-design.log")"; exit 1; }
/usr/bin/python3 - "$work" <<'PY'
import csv, json, os, sys
w = sys.argv[1]
first = list(csv.DictReader(open(f"{w}/farm/results.csv")))
second = list(csv.DictReader(open(f"{w}/farm/round-1/results.csv")))
ok1 = len(first) == 9 and len(second) == 4 and all(r["status"] == "ok" for r in first + second)
print(("PASS" if ok1 else "FAIL") + f"  {len(first)} design points and {len(second)} proposed ones, all ok")
pngs = [f"map_{o}.png" for o in ("layer_throughput", "layer_roughness", "layer_porosity", "layer_mass", "heap_mass", "hybrid")]
missing = [p for p in pngs if not os.path.getsize(f"{w}/map/{p}") > 0] if all(os.path.exists(f"{w}/map/{p}") for p in pngs) else pngs
ok2 = not missing
print(("PASS" if ok2 else "FAIL") + f"  map PNGs: {', '.join(pngs)}" + (f" (missing {missing})" if missing else ""))
q = json.load(open(f"{w}/map/query.json"))
t = json.load(open(f"{w}/train/train.json"))
ok3 = "answer" in q and t["rows"] == 13
cv = t["cross_validation_pooled"]
print(("PASS" if ok3 else "FAIL") + f"  query answered ({q['points_within']} grid points within the limits; answer {q['answer'] and q['answer']['inputs']}); CV R: " + ", ".join(f"{k} {v['r']:.2f}" for k, v in cv.items()))
# Throughput grows with U over the design: the surrogate must have learnt at least that.
ok4 = cv["layer_throughput"]["r"] > 0.9
print(("PASS" if ok4 else "FAIL") + f"  Qs predicted on held-out runs (R {cv['layer_throughput']['r']:.3f} > 0.9)")
sys.exit(0 if ok1 and ok2 and ok3 and ok4 else 1)
PY
