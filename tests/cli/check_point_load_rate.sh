#!/usr/bin/env bash
# Is config/point-load.ini's loading rate (2 mm/s, 10 x the thesis' 0.2 mm/s) quasi-static?
# Eight cores (seeds 1-8) are each made and tested at 2 mm/s, and the same core is tested again
# from its sample file at 0.5 mm/s. The paired relative difference of the failure loads must be
# consistent with zero: its 99 % confidence interval (Student t, 7 degrees of freedom) holds 0.
# The cores' failure loads scatter by 6-14 %, so the interval is about +-21 % wide: a rate
# effect like 8 mm/s's on the thesis-law core (+34 %) would not pass. About 8 minutes.
# Usage: check_point_load_rate.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail=0
for seed in 1 2 3 4 5 6 7 8; do
  common=(--set simulation.seed=$seed --set output.snapshot_interval=0)
  "$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/point-load.ini" "${common[@]}" \
    --set output.dir=s$seed-2 >s$seed-2.log 2>&1 || { echo "FAIL  seed $seed at 2 mm/s: $(tail -3 s$seed-2.log)"; fail=1; }
  "$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/point-load.ini" "${common[@]}" \
    --set point_load.sample=s$seed-2/sample.h5 --set point_load.loading_rate=0.5mm/s \
    --set output.dir=s$seed-0.5 >s$seed-0.5.log 2>&1 || { echo "FAIL  seed $seed at 0.5 mm/s: $(tail -3 s$seed-0.5.log)"; fail=1; }
done
"$py" - <<'PY' || fail=1
import json, math
def load(d):
    s = json.load(open(f"{d}/summary.json"))
    return s.get("point_load.failure_load_N", s.get("point_load", {}).get("failure_load_N"))
fast = [load(f"s{k}-2") for k in range(1, 9)]
slow = [load(f"s{k}-0.5") for k in range(1, 9)]
rel = [s / f - 1 for s, f in zip(slow, fast)]
n = len(rel)
mean = sum(rel) / n
se = math.sqrt(sum((r - mean) ** 2 for r in rel) / (n - 1) / n)
t99 = 3.499  # Student t, two-sided 99 %, 7 degrees of freedom
lo, hi = mean - t99 * se, mean + t99 * se
print("       P at 2 mm/s:   " + ", ".join(f"{p:.4g}" for p in fast) + " N")
print("       P at 0.5 mm/s: " + ", ".join(f"{p:.4g}" for p in slow) + " N")
ok = lo <= 0.0 <= hi
print(("PASS" if ok else "FAIL") + f"  P(0.5 mm/s) / P(2 mm/s) - 1 = {100 * mean:+.1f} % (99 % interval {100 * lo:+.1f} .. {100 * hi:+.1f} %): no rate effect resolved")
raise SystemExit(0 if ok else 1)
PY
exit $fail
