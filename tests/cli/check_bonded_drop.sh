#!/usr/bin/env bash
# The [bonds] section end to end: config/bonded-drop.ini cut to its impact (10 ms) on 1 and 2
# ranks: bonds formed and broken, the same counts on both, the counts in timeseries.csv.
# Usage: check_bonded_drop.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail=0
for n in 1 2; do
  "$mpiexec" --oversubscribe -n $n "$exe" "$src/config/bonded-drop.ini" --set simulation.duration=10ms \
    --set output.dir=np$n --set output.snapshot_interval=0 >np$n.log 2>&1 ||
    { echo "FAIL  bonded drop on $n rank(s): $(tail -3 np$n.log)"; fail=1; }
done
"$py" - <<'PY' || fail=1
import csv, json
s1, s2 = (json.load(open(f"np{n}/summary.json")) for n in (1, 2))
b1, b2 = s1["bonds"], s2["bonds"]
rows = list(csv.DictReader(open("np2/timeseries.csv")))
first = int(float(rows[0]["bonds_intact"]))
broken = b1["broken_tension"] + b1["broken_shear"]
ok1 = first > 10000 and broken > 0 and b1["intact"] + broken <= first
print(("PASS" if ok1 else "FAIL") + f"  {first} bonds formed, {broken} broken at the impact ({b1['broken_tension']} in tension, {b1['broken_shear']} in shear), {b1['intact']} intact")
ok2 = b1 == b2
print(("PASS" if ok2 else "FAIL") + f"  1 and 2 ranks break the same bonds: {b1} / {b2}")
# The bonds as lines for ParaView: the last snapshot holds one segment per intact bond, each
# about a grain diameter (1.02 x 500 um, stretched or squeezed by less than a tenth) long.
import glob, h5py, numpy as np, xml.etree.ElementTree as ET
last = sorted(glob.glob("np2/snapshots/mesh_bonds_*.h5"))[-1]
with h5py.File(last) as f:
    v, seg = f["vertices"][:], f["segments"][:]
length = np.linalg.norm(v[seg[:, 0]] - v[seg[:, 1]], axis=1)
grids = ET.parse("np2/mesh_bonds.xdmf").getroot().iter("Grid")
topo = [t.get("TopologyType") for t in ET.parse("np2/mesh_bonds.xdmf").getroot().iter("Topology")]
ok3 = len(seg) == b2["intact"] and 0.9 * 510e-6 < length.min() and length.max() < 1.12 * 510e-6 and set(topo) == {"Polyline"}
print(("PASS" if ok3 else "FAIL") + f"  {last}: {len(seg)} bond lines (intact {b2['intact']}), lengths {length.min() * 1e6:.0f}-{length.max() * 1e6:.0f} um, XDMF {set(topo)}")
raise SystemExit(0 if ok1 and ok2 and ok3 else 1)
PY
exit $fail
