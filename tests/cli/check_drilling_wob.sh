#!/usr/bin/env bash
# The thesis' WoB trend (ch. 11.2: halving the WoB roughly doubles the time to reach a depth):
# three Castlegate-strength cores (seeds 1-3) each drilled to a quarter of their height at
# 60 N and at 30 N. The direction must hold on every core (halving the WoB takes longer); the
# ratio of the times is reported with its scatter beside the thesis' about 2. About 5 minutes.
# Usage: check_drilling_wob.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail=0
for seed in 1 2 3; do
  "$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/point-load-castlegate.ini" --set simulation.seed=$seed \
    --set output.dir=core$seed --set output.snapshot_interval=0 >core$seed.log 2>&1 ||
    { echo "FAIL  core $seed: $(tail -3 core$seed.log)"; fail=1; }
  for w in 60 30; do
    "$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/drilling.ini" --set drilling.sample=core$seed/sample.h5 \
      --set drilling.wob=${w}N --set output.dir=drill$seed-$w --set output.snapshot_interval=0 \
      >drill$seed-$w.log 2>&1 || { echo "FAIL  drilling core $seed at $w N: $(tail -3 drill$seed-$w.log)"; fail=1; }
  done
done
"$py" - <<'PY' || fail=1
import json, math
def get(d):
    s = json.load(open(f"{d}/summary.json"))
    return {k[len("drilling."):]: v for k, v in s.items() if k.startswith("drilling.")} or s["drilling"]
ratios, ok = [], True
for seed in (1, 2, 3):
    hi, lo = get(f"drill{seed}-60"), get(f"drill{seed}-30")
    t_hi = hi["time_to_depth_s"] if hi["reached"] else float("inf")
    t_lo = lo["time_to_depth_s"] if lo["reached"] else float("inf")
    r = t_lo / t_hi
    ratios.append(r)
    ok &= r > 1
    print(f"       core {seed}: {t_hi * 1e3:.4g} ms at 60 N, {t_lo * 1e3:.4g} ms at 30 N (ratio {r:.3g}); RoP {hi['rate_of_penetration_m_per_s'] * 1e3:.3g} / {lo['rate_of_penetration_m_per_s'] * 1e3:.3g} mm/s")
finite = [r for r in ratios if math.isfinite(r)]
mean = sum(finite) / len(finite) if finite else float("inf")
sd = math.sqrt(sum((r - mean) ** 2 for r in finite) / (len(finite) - 1)) if len(finite) > 1 else float("nan")
print(("PASS" if ok else "FAIL") + f"  halving the WoB takes longer on every core: time ratio {mean:.3g} +- {sd:.2g} (sd of {len(finite)}; the thesis: about 2)")
raise SystemExit(0 if ok else 1)
PY
exit $fail
