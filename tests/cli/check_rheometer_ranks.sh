#!/usr/bin/env bash
# The rheometer's blade force and torque history must not depend on the rank count: the same
# reduced case on 1 and 2 ranks gives rheometer.csv rows that agree to round-off (the blade
# sums are the only rank-dependent additions). Also checks eq. 6.5 on the written rows and
# that the cumulative energy is the integral of the energy gradient over the blade's descent.
# Usage: check_rheometer_ranks.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
small=(--quiet --set insert.fill.count=700 --set rheometer.settle_time=0.3s
       --set rheometer.end_height=1.5mm)
for n in 1 2; do
  timeout 600 "$mpiexec" --oversubscribe -n $n "$pstac" \
    "$src/config/rheometer-glass-beads-small.ini" "${small[@]}" --set output.dir=np$n
done
"$py" - <<'PY'
import csv, json, math
def rows(d):
    r = list(csv.reader(open(d + "/rheometer.csv")))
    return r[0], [[float(v) for v in x] for x in r[1:]]
h1, a = rows("np1")
h2, b = rows("np2")
assert h1 == h2, (h1, h2)
ok = len(a) == len(b) and len(a) > 20
print(("PASS" if ok else "FAIL"), f" rows: {len(a)} (1 rank) and {len(b)} (2 ranks)")
fmax = max(abs(r[2]) for r in a)
tmax = max(abs(r[3]) for r in a)
df = max(abs(x[2] - y[2]) for x, y in zip(a, b))
dt = max(abs(x[3] - y[3]) for x, y in zip(a, b))
ok_f = fmax > 0 and df <= 1e-9 * fmax
ok_t = tmax > 0 and dt <= 1e-9 * tmax
print(("PASS" if ok_f else "FAIL"), f" force: largest |F| {fmax:.4g} N, largest 1-vs-2-rank difference {df:.3g} N (limit 1e-9 |F|max)")
print(("PASS" if ok_t else "FAIL"), f" torque: largest |T| {tmax:.4g} N m, difference {dt:.3g} N m (limit 1e-9 |T|max)")
s = json.load(open("np2/summary.json"))
R = s["blade"]["radius_m"]; al = s["blade"]["helix_angle_rad"]
g_err = max(abs(r[4] - (r[3] / (R * math.tan(abs(al))) + r[2])) for r in b)
gmax = max(abs(r[4]) for r in b)
ok_g = g_err <= 1e-9 * gmax
print(("PASS" if ok_g else "FAIL"), f" eq. 6.5 on every row: largest |dE/dh - (T/(R tan a) + F)| = {g_err:.3g} J/m")
# Energy = sum of gradient x height step: bins of equal time, so of equal descent, except the
# last one, which the test's end cuts short; compare up to the row before it. A bin holds a
# whole number of steps, so its duration differs from the sample interval by up to one step:
# the bound on the difference is dt / interval (0.6 % here).
e = 0.0
dh = abs(b[1][1] - b[0][1])
for r in b[:-1]:
    e += r[4] * dh
bound = s["time_step_s"] / (b[1][0] - b[0][0]) if "time_step_s" in s else 0.0
ok_e = bound > 0 and abs(e - b[-2][5]) <= bound * b[-2][5]
print(("PASS" if ok_e else "FAIL"), f" cumulative energy {b[-2][5]*1e3:.6g} mJ vs sum of dE/dh dh {e*1e3:.6g} mJ (bound dt/interval = {100*bound:.2f} %)")
raise SystemExit(0 if (ok and ok_f and ok_t and ok_g and ok_e) else 1)
PY
