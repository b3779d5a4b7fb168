#!/usr/bin/env bash
# scenario = point_load end to end on config/point-load.ini (18 x 11.5 mm of 1.5 mm grains, about
# 880, parallel bonds):
# the mould run writes its sample and a load curve; the same test from the sample file on 1 and
# 2 ranks gives the same curve bit for bit; P, D, I_s and sigma_c agree with eqs. 10.8-10.9;
# the test from it starts with the same bonds; the plot script draws it; a sample from another
# mould is refused; the same sample loaded diametrally (held by guides) splits. (The loading
# rate: long/point_load_rate.)
# Usage: check_point_load.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
export PYTHONPATH="$src/tests/cli${PYTHONPATH:+:$PYTHONPATH}" # checks.py
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail=0
small=(--set output.snapshot_interval=0 --set point_load.loading_rate=5mm/s)
"$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/point-load.ini" "${small[@]}" \
  --set output.dir=made >made.log 2>&1 || { echo "FAIL  the mould run: $(tail -3 made.log)"; fail=1; }
for n in 1 2; do
  "$mpiexec" --oversubscribe -n $n "$exe" "$src/config/point-load.ini" "${small[@]}" \
    --set point_load.sample=made/sample.h5 --set output.dir=from$n >from$n.log 2>&1 ||
    { echo "FAIL  the test from the sample on $n rank(s): $(tail -3 from$n.log)"; fail=1; }
done
"$py" - <<'PY' || fail=1
import csv, json
from checks import check, finish
def curve(d):
    return [r for r in csv.DictReader(l for l in open(f"{d}/load_displacement.csv") if not l.startswith("#"))]
s = json.load(open("made/summary.json"))
pl = {k[len("point_load."):]: v for k, v in s.items() if k.startswith("point_load.")} or s["point_load"]
P, D, Is, k = pl["failure_load_N"], pl["platen_distance_m"], pl["strength_index_Pa"], pl["k_factor"]
c = curve("made")
check(len(c) > 20 and P > 0 and abs(max(float(r["load"]) for r in c) - P) <= 1e-8 * P and pl["failed"],
      f"the mould run: {len(c)} load rows, failed at P = {P:.4g} N (the curve's largest load)")
check(abs(Is - P / D**2) <= 1e-12 * Is and abs(pl["ucs_Pa"] - k * Is) <= 1e-12 * pl["ucs_Pa"],
      f"I_s = P/D^2 = {Is:.4g} Pa with D = {D * 1e3:.4g} mm, sigma_c = k I_s = {pl['ucs_Pa']:.4g} Pa (k = {k})")
D0 = float(c[0]["platen_distance"]) + float(c[0]["displacement"])  # at the start of loading
track = max(abs(D0 - float(r["displacement"]) - float(r["platen_distance"])) for r in c)
check(abs(D0 - 11.5e-3) < 0.1 * 11.5e-3 and track < 1e-9 and pl["bonds_at_loading"] > 2000,
      f"D starts at {D0 * 1e3:.4g} mm (the core height 11.5 mm and the clearances) and shrinks by the travel (to {track:.1e} m); {pl['bonds_at_loading']} bonds when loading began")
frac = list(csv.DictReader(l for l in open("made/fracture.csv") if not l.startswith("#")))
b = s["bonds"] if "bonds" in s else {k[6:]: v for k, v in s.items() if k.startswith("bonds.")}
check(len(frac) == b["broken_tension"] + b["broken_shear"],
      f"fracture.csv lists every broken bond ({len(frac)})")
c1, c2 = curve("from1"), curve("from2")
check(len(c1) > 20 and c1 == c2, f"from the sample file: 1 and 2 ranks give the same {len(c1)} rows bit for bit")
# The sample file holds the core as the mould run tested it: the same bonds when loading begins.
s1 = json.load(open("from1/summary.json"))
pl1 = {k[len("point_load."):]: v for k, v in s1.items() if k.startswith("point_load.")} or s1["point_load"]
check(pl1["bonds_at_loading"] == pl["bonds_at_loading"],
      f"the test from sample.h5 starts with the mould run's {pl['bonds_at_loading']} bonds ({pl1['bonds_at_loading']})")
finish()
PY
"$py" "$src/scripts/plot_point_load.py" made >plot.log 2>&1 && [[ -s made/point_load.png ]] &&
  echo "PASS  scripts/plot_point_load.py drew made/point_load.png" ||
  { echo "FAIL  plot: $(tail -3 plot.log)"; fail=1; }
# A sample made in another mould is refused with the reason, on every rank.
"$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/point-load.ini" "${small[@]}" \
  --set point_load.core_height=11mm --set point_load.sample=made/sample.h5 \
  --set output.dir=other >other.log 2>&1
rc=$?
if [[ $rc -ne 0 ]] && grep -q "made in another mould" other.log; then
  echo "PASS  a sample from another mould: exit $rc, '$(grep -o 'the sample was made in another mould[^;]*' other.log | head -1)'"
else
  echo "FAIL  a sample from another mould: exit $rc: $(tail -3 other.log)"
  fail=1
fi
# Diametral loading of the same sample (across its side, held by frictionless guides): it fails,
# D is the squeezed diameter, the fracture is mostly tensile (a split between the tips), and the
# guides' largest force is reported beside the failure load.
"$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/point-load-diametral.ini" "${small[@]}" \
  --set point_load.sample=made/sample.h5 --set output.dir=diametral >diametral.log 2>&1 ||
  { echo "FAIL  the diametral test: $(tail -3 diametral.log)"; fail=1; }
"$py" - <<'PY' || fail=1
import csv, json
from checks import check, finish
s = json.load(open("diametral/summary.json"))
p = s["point_load"]
D, P = p["platen_distance_m"], p["failure_load_N"]
check(p["loading"] == "diametral" and p["failed"] and P > 0,
      f"diametral: failed at P = {P:.4g} N")
check(0.7 * 18e-3 < D < 18e-3, f"diametral: D = {D * 1e3:.4g} mm, the 18 mm diameter squeezed")
check(abs(p["strength_index_Pa"] - P / D ** 2) <= 1e-9 * P / D ** 2, "diametral: I_s = P / D^2")
b = s["bonds"]
share = b["broken_tension"] / max(1, b["broken_tension"] + b["broken_shear"])
check(share > 0.5, f"diametral: {share:.0%} of the {b['broken_tension'] + b['broken_shear']} "
      "broken bonds broke in tension (a split)")
# When the peak came (load_displacement.csv), and what the guides held until then.
curve = list(csv.DictReader(l for l in open("diametral/load_displacement.csv") if not l.startswith("#")))
t_peak = min(curve, key=lambda r: abs(float(r["displacement"]) - p["failure_displacement_m"]))["time"]
rows = list(csv.DictReader(l for l in open("diametral/timeseries.csv") if not l.startswith("#")))
def guide_max(rs):
    return max([abs(float(r[c])) for r in rs for c in r if c.startswith("mesh_guide") and "_f" in c] or [0.0])
before = guide_max([r for r in rows if float(r["time [s]"]) <= float(t_peak)])
print(f"INFO  diametral: the guides' largest force until the peak {before:.3g} N ({before / P:.0%} of "
      f"P), over the whole run {guide_max(rows):.3g} N")
finish()
PY
# Sample preparation under a confining pressure: the piston's servo holds 3 kPa (11 times the
# stress the displacement-driven piston reaches) until bonding; the core comes out lower and
# denser, with more bonds. The servo creeps onto the target while the damped bed keeps yielding:
# after a 100 ms hold it reached 0.88 of it when this test was written, hence 15 %.
"$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/point-load.ini" "${small[@]}" \
  --set point_load.confining_pressure=3kPa --set point_load.hold_time=100ms \
  --set output.dir=confined >confined.log 2>&1 ||
  { echo "FAIL  the confined preparation: $(tail -3 confined.log)"; fail=1; }
"$py" - <<'PY' || fail=1
import json
from checks import check, finish
free = json.load(open("made/summary.json"))["point_load"]
conf = json.load(open("confined/summary.json"))["point_load"]
s, h = conf["stress_at_bonding_Pa"], conf["pressed_height_m"]
check(abs(s - 3e3) <= 0.15 * 3e3 and free["stress_at_bonding_Pa"] < 0.5 * s,
      f"confined: {s:.4g} Pa on the piston at bonding (target 3000 Pa; "
      f"{free['stress_at_bonding_Pa']:.4g} Pa driven to the height)")
check(h < 0.95 * free["pressed_height_m"] and conf["bonds_at_loading"] > free["bonds_at_loading"],
      f"confined: bonded at {h * 1e3:.4g} mm (driven: {free['pressed_height_m'] * 1e3:.4g} mm) "
      f"with {conf['bonds_at_loading']} bonds ({free['bonds_at_loading']})")
check(0.0 < conf["floor_stress_at_bonding_Pa"] < s,
      f"confined: the floor carries {conf['floor_stress_at_bonding_Pa']:.4g} Pa (the tube's friction the rest)")
finish()
PY
exit $fail
