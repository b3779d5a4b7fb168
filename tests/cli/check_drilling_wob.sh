#!/usr/bin/env bash
# The thesis' drilling trends on three Castlegate-strength cores (seeds 1-3), each drilled to a
# quarter of its height: at 60 N and at 30 N (ch. 11.2: halving the WoB roughly doubles the time
# to reach a depth), and wet at 60 N (ch. 11.3: the wet bit is slower) with the film force of a
# 20 um film of a 0.03 Pa s mud. The directions must hold on every core; the ratios are reported
# with their scatter. About 10 minutes.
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
  for w in 60 30 wet; do
    extra=(--set drilling.wob=${w}N)
    [[ $w == wet ]] && extra=(--set drilling.wob=60N --set drilling.fluid=film --set drilling.film_thickness=20um
      --set drilling.fluid_viscosity=0.03)
    "$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/drilling.ini" --set drilling.sample=core$seed/sample.h5 \
      "${extra[@]}" --set output.dir=drill$seed-$w --set output.snapshot_interval=0 \
      >drill$seed-$w.log 2>&1 || { echo "FAIL  drilling core $seed ($w): $(tail -3 drill$seed-$w.log)"; fail=1; }
  done
done
"$py" - <<'PY' || fail=1
import json, math
def get(d):
    s = json.load(open(f"{d}/summary.json"))
    return {k[len("drilling."):]: v for k, v in s.items() if k.startswith("drilling.")} or s["drilling"]
def time_of(d):
    return d["time_to_depth_s"] if d["reached"] else float("inf")
def spread(rs):
    finite = [r for r in rs if math.isfinite(r)]
    mean = sum(finite) / len(finite) if finite else float("inf")
    sd = math.sqrt(sum((r - mean) ** 2 for r in finite) / (len(finite) - 1)) if len(finite) > 1 else float("nan")
    return mean, sd, len(finite)
wob, wet, ok = [], [], True
for seed in (1, 2, 3):
    hi, lo, w = get(f"drill{seed}-60"), get(f"drill{seed}-30"), get(f"drill{seed}-wet")
    wob.append(time_of(lo) / time_of(hi))
    wet.append(time_of(w) / time_of(hi))
    ok &= wob[-1] > 1 and wet[-1] > 1
    print(f"       core {seed}: {time_of(hi) * 1e3:.4g} ms at 60 N, {time_of(lo) * 1e3:.4g} ms at 30 N, {time_of(w) * 1e3:.4g} ms wet at 60 N (film force {w['film_force_N']:.3g} N); RoP {hi['rate_of_penetration_m_per_s'] * 1e3:.3g} / {lo['rate_of_penetration_m_per_s'] * 1e3:.3g} / {w['rate_of_penetration_m_per_s'] * 1e3:.3g} mm/s")
m, sd, n = spread(wob)
print(("PASS" if all(r > 1 for r in wob) else "FAIL") + f"  halving the WoB takes longer on every core: time ratio {m:.3g} +- {sd:.2g} (sd of {n}; the thesis: about 2)")
m, sd, n = spread(wet)
print(("PASS" if all(r > 1 for r in wet) else "FAIL") + f"  wet takes longer than dry on every core: time ratio {m:.3g} +- {sd:.2g} (sd of {n})")
raise SystemExit(0 if ok else 1)
PY
exit $fail
