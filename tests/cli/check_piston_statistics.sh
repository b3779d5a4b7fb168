#!/usr/bin/env bash
# Force-controlled mesh on 1 and 2 ranks: the summed particle load moves the piston, so the
# runs differ at round-off and then by the bed's own chaos; what must agree are statistics.
# The mean force on the resting piston over the second half of the run must equal its load
# (applied force + weight, 0.02 N + 2 g x 9.81 m/s2) within 1 % on each rank count, and the
# two means within 1 % of each other. The largest pointwise difference is printed.
# Usage: check_piston_statistics.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
rm -rf "$work"
mkdir -p "$work"
cd "$src/config"
for n in 1 2; do
  timeout 300 "$mpiexec" --oversubscribe -n $n "$pstac" piston-demo.ini --quiet \
    --set output.dir="$work/np$n"
done
python3 - "$work" <<'PY'
import csv, sys
work = sys.argv[1]
load = 0.02 + 0.002 * 9.81
def series(n):
    with open(f"{work}/np{n}/timeseries.csv") as f:
        rows = list(csv.reader(f))
    k = rows[0].index("mesh_piston_fz [N]")
    data = [(float(r[0]), float(r[1]), float(r[k])) for r in rows[1:]]
    return data
a, b = series(1), series(2)
t_end = a[-1][0]
mean = lambda d: sum(f for t, _, f in d if t > 0.5 * t_end) / sum(1 for t, _, _ in d if t > 0.5 * t_end)
ma, mb = mean(a), mean(b)
worst = max(abs(x[2] - y[2]) for x, y in zip(a, b)) / load
ok = True
for name, passed, text in [
    ("1 rank: mean piston force equals its load", abs(ma - load) < 0.01 * load, f"{ma:.6g} N vs {load:.6g} N"),
    ("2 ranks: mean piston force equals its load", abs(mb - load) < 0.01 * load, f"{mb:.6g} N"),
    ("1 vs 2 ranks: means agree within 1 %", abs(ma - mb) < 0.01 * load, f"{abs(ma - mb) / load:.3g} of the load"),
    ("same particle count", a[-1][1] == b[-1][1], f"{a[-1][1]:.0f} and {b[-1][1]:.0f}"),
]:
    print(f'{"PASS" if passed else "FAIL"}  {name}: {text}')
    ok = ok and passed
print(f"INFO  largest pointwise difference of the piston force, 1 vs 2 ranks: {worst:.3g} of the load "
      "(not bit-identical: the load is a sum over ranks that feeds back)")
sys.exit(0 if ok else 1)
PY
