#!/usr/bin/env bash
# scenario = drilling end to end: config/point-load-castlegate.ini makes a core, config/drilling.ini
# drills it at 60 N on 2 ranks: the bit reaches the target depth, drilling.csv and summary.json
# hold depth, RoP, torque, MSE (Teale's formula from the run's own WoB, torque and RoP) and
# cuttings, the bit's Archard wear per triangle (bit_wear.csv, bit_wear.vtk), worst on a blade;
# a user STL (the D5731 cone) drills too; the plot script draws it. About 50 s.
# Usage: check_drilling.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
export PYTHONPATH="$src/tests/cli${PYTHONPATH:+:$PYTHONPATH}" # checks.py
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail=0
"$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/point-load-castlegate.ini" \
  --set output.dir=core --set output.snapshot_interval=0 >core.log 2>&1 ||
  { echo "FAIL  making the core: $(tail -3 core.log)"; fail=1; }
"$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/drilling.ini" --set drilling.sample=core/sample.h5 \
  --set drilling.wob=60N --set drilling.max_time=0.1s --set output.dir=drill \
  --set output.snapshot_interval=0 >drill.log 2>&1 || { echo "FAIL  drilling: $(tail -3 drill.log)"; fail=1; }
# A user STL as the bit: the D5731 platen cone, point down, from geometry/.
"$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/drilling.ini" --set drilling.sample=core/sample.h5 \
  --set drilling.bit=file --set drilling.bit_file="$src/geometry/d5731_platen_cone.stl" \
  --set drilling.max_time=50ms --set output.dir=stl --set output.snapshot_interval=0 >stl.log 2>&1 ||
  { echo "FAIL  drilling with an STL bit: $(tail -3 stl.log)"; fail=1; }
"$py" - <<'PY' || fail=1
import csv, json, math
from checks import check, finish
s = json.load(open("drill/summary.json"))
d = {k[len("drilling."):]: v for k, v in s.items() if k.startswith("drilling.")} or s["drilling"]
rows = list(csv.DictReader(l for l in open("drill/drilling.csv") if not l.startswith("#")))
depth = [float(r["depth"]) for r in rows]
check(d["reached"] and depth[-1] >= d["target_depth_m"] and len(rows) > 10,
      f"the bit reached {d['target_depth_m'] * 1e3:.3g} mm at t = {d['time_to_depth_s'] * 1e3:.3g} ms ({len(rows)} rows)")
check(d["rate_of_penetration_m_per_s"] > 0 and d["torque_N_m"] > 0 and d["cuttings"] > 0,
      f"RoP {d['rate_of_penetration_m_per_s'] * 1e3:.3g} mm/s, torque {d['torque_N_m'] * 1e3:.3g} N mm, {d['cuttings']} cuttings")
area = math.pi * (d["bit_diameter_m"] / 2) ** 2
mse = d["wob_N"] / area + (d["rpm"] * 2 * math.pi / 60) * d["torque_N_m"] / (area * d["rate_of_penetration_m_per_s"])
check(abs(mse - d["mse_Pa"]) <= 1e-9 * mse, f"MSE = WoB/A + omega T/(A RoP) = {mse * 1e-3:.4g} kPa")
wear = list(csv.DictReader(l for l in open("drill/bit_wear.csv") if not l.startswith("#")))
vol = sum(float(w["volume"]) for w in wear)
vtk = open("drill/bit_wear.vtk").read()
# The blades do the cutting: the most worn triangle lies on one (below the face, which is the
# top of the blades' height above the bit's lowest point).
z = [float(w["z"]) for w in wear]
most = max(wear, key=lambda w: float(w["volume"]))
check(vol > 0 and abs(vol - d["wear_volume_m3"]) <= 1e-9 * vol and "CELL_DATA" in vtk and "wear_depth" in vtk
      and float(most["z"]) < min(z) + 1.5e-3,
      f"Archard wear of the bit: {vol * 1e9:.4g} mm3 over {sum(float(w['volume']) > 0 for w in wear)} triangles, most on a blade (z {float(most['z']) * 1e3:.3g} mm, lowest {min(z) * 1e3:.3g} mm); bit_wear.vtk holds it per triangle")
t = json.load(open("stl/summary.json"))
t = {k[len("drilling."):]: v for k, v in t.items() if k.startswith("drilling.")} or t["drilling"]
rows = list(csv.DictReader(l for l in open("stl/drilling.csv") if not l.startswith("#")))
check(float(rows[-1]["depth"]) > 0.5e-3 and t["bit_diameter_m"] > 0.02,
      f"an STL bit (the platen cone, {t['bit_diameter_m'] * 1e3:.3g} mm across its base) drills {float(rows[-1]['depth']) * 1e3:.3g} mm")
finish()
PY
"$py" "$src/scripts/plot_drilling.py" drill >plot.log 2>&1 && [[ -s drill/drilling.png ]] &&
  echo "PASS  scripts/plot_drilling.py drew drill/drilling.png" || { echo "FAIL  plot: $(tail -3 plot.log)"; fail=1; }
exit $fail
