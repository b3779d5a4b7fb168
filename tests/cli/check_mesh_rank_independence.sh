#!/usr/bin/env bash
# Rank independence with moving meshes: the FT4 blade demo (vessel + helical blade, a pour)
# on 1, 2 and 4 ranks must give the same particle count, energies and mesh force and torque
# history. Particle trajectories are identical bit for bit; the mesh totals are sums over
# ranks, so they agree to round-off of the reduction order (tolerance 1e-9 of the column's
# largest magnitude).
# Usage: check_mesh_rank_independence.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
rm -rf "$work"
mkdir -p "$work"
cd "$src/config"
for n in 1 2 4; do
  timeout 300 "$mpiexec" --oversubscribe -n $n "$pstac" ft4-blade-demo.ini --quiet \
    --set simulation.duration=0.15s --set output.dir="$work/np$n" \
    --set output.timeseries_interval=1ms 2>/dev/null
done
python3 - "$work" <<'PY'
import csv, sys
work = sys.argv[1]
def load(n):
    with open(f"{work}/np{n}/timeseries.csv") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]
head, ref = load(1)
mesh_cols = [k for k, h in enumerate(head) if h.startswith("mesh_")]
assert mesh_cols, "no mesh columns"
peak = {k: max(abs(r[k]) for r in ref) for k in mesh_cols}
assert all(peak[k] > 0 for k in mesh_cols if "blade_f" in head[k]), "the blade never touched"
ok = True
for n in (2, 4):
    h, rows = load(n)
    if h != head or len(rows) != len(ref):
        print(f"FAIL  np={n}: {len(rows)} rows, reference {len(ref)}"); ok = False; continue
    worst, where = 0.0, ""
    for a, b in zip(ref, rows):
        if a[1] != b[1]:
            print(f"FAIL  np={n}: {b[1]} particles at t = {b[0]}, reference {a[1]}"); ok = False; break
        ke = abs(a[2] - b[2]) / max(abs(a[2]), 1e-300)
        if ke > 1e-12:
            print(f"FAIL  np={n}: kinetic energy differs by {ke:.3g} at t = {a[0]}"); ok = False; break
        for k in mesh_cols:
            e = abs(a[k] - b[k]) / peak[k] if peak[k] > 0 else abs(b[k])
            if e > worst: worst, where = e, f"{head[k]} at t = {a[0]:.4f}"
    status = "PASS" if worst <= 1e-9 else "FAIL"
    ok = ok and worst <= 1e-9
    print(f"{status}  np={n}: mesh force/torque history, largest difference {worst:.3g} of the "
          f"column's peak ({where}); particles and energies match")
sys.exit(0 if ok else 1)
PY
