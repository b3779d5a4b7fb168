#!/usr/bin/env bash
# Wet drilling, coupled (issue 19): config/coupled/wet-drilling.ini, the grains of a
# Castlegate-strength core in pstac's fluid (unresolved CFD-DEM, both ways) while the bit drills.
# Work folder drilling_coupled (about 35 s): one core, drilled wet with water on 2 ranks: the
# bit reaches the depth, coupling.csv and the fluid's snapshots are written, the fluid took
# fluid steps and pushed on the grains. Work folder drilling_coupled_trend (long, about 4 min):
# three cores (seeds 1-3) drilled dry, wet with water and wet with a 0.03 Pa s mud at 60 N; the
# time to depth wet over dry per core, with its scatter (reported, not judged: no direction is
# expected, see docs/coupling.md).
# Usage: check_drilling_coupled.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
export PYTHONPATH="$src/tests/cli${PYTHONPATH:+:$PYTHONPATH}" # checks.py
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail=0
seeds=1
kinds="water"
[[ $(basename "$work") == drilling_coupled_trend ]] && seeds="1 2 3" && kinds="dry water mud"
for seed in $seeds; do
  "$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/point-load-castlegate.ini" --set simulation.seed=$seed \
    --set output.dir=core$seed --set output.snapshot_interval=0 >core$seed.log 2>&1 ||
    { echo "FAIL  core $seed: $(tail -3 core$seed.log)"; fail=1; }
  for k in $kinds; do
    extra=()
    [[ $k == dry ]] && extra=(--set drilling.fluid=dry)
    [[ $k == mud ]] && extra=(--set fluid.viscosity=30mPa.s)
    "$mpiexec" --oversubscribe -n 2 "$exe" "$src/config/coupled/wet-drilling.ini" \
      --set drilling.sample=core$seed/sample.h5 "${extra[@]}" --set output.dir=drill$seed-$k \
      --set output.snapshot_interval=0 >drill$seed-$k.log 2>&1 ||
      { echo "FAIL  drilling core $seed ($k): $(tail -3 drill$seed-$k.log)"; fail=1; }
  done
done
SEEDS="$seeds" KINDS="$kinds" "$py" - <<'PY' || fail=1
import csv, glob, json, math, os
from checks import check, finish
def get(d):
    return json.load(open(f"{d}/summary.json"))
def time_of(s):
    return s["drilling"]["time_to_depth_s"] if s["drilling"]["reached"] else float("inf")
seeds, kinds = os.environ["SEEDS"].split(), os.environ["KINDS"].split()
for seed in seeds:
    d = f"drill{seed}-water"
    s = get(d)
    rows = list(csv.DictReader(open(f"{d}/coupling.csv")))
    drag = max(math.hypot(float(r["drag_x [N]"]), float(r["drag_y [N]"])) for r in rows)
    check(s["drilling"]["reached"], f"core {seed}, wet (water, coupled): the bit reached "
          f"{s['drilling']['target_depth_m'] * 1e3:.3g} mm at {time_of(s) * 1e3:.4g} ms")
    check(s["coupling"]["fluid_steps"] > 10 and len(rows) == s["coupling"]["fluid_steps"] and
          glob.glob(f"{d}/snapshots/fluid_*.h5") and os.path.exists(f"{d}/fluid.xdmf"),
          f"{s['coupling']['fluid_steps']} fluid steps, coupling.csv rows and fluid snapshots")
    check(drag > 0.0, f"the fluid's largest drag on the grains across the axis {drag:.3g} N "
          f"(the WoB is {s['drilling']['wob_N']:.3g} N)")
    # The bit in the fluid: the fluid's axial force on it each fluid step, and its torque.
    fz = [float(r["bit_fluid_force_z [N]"]) for r in rows]
    tz = [float(r["bit_fluid_torque_z [N m]"]) for r in rows]
    check(max(abs(v) for v in fz) > 0.0 and max(abs(v) for v in tz) > 0.0,
          f"the fluid's load on the bit: axial force mean {sum(fz) / len(fz):.3g} N (largest "
          f"{max(abs(v) for v in fz):.3g} N), torque mean {sum(tz) / len(tz):.3g} N m")
if "dry" in kinds:
    for k in ("water", "mud"):
        ratios = []
        for seed in seeds:
            dry, wet = get(f"drill{seed}-dry"), get(f"drill{seed}-{k}")
            ratios.append(time_of(wet) / time_of(dry))
            print(f"INFO  core {seed}: {time_of(dry) * 1e3:.4g} ms dry, {time_of(wet) * 1e3:.4g} ms "
                  f"wet ({k}); RoP {dry['drilling']['rate_of_penetration_m_per_s'] * 1e3:.3g} / "
                  f"{wet['drilling']['rate_of_penetration_m_per_s'] * 1e3:.3g} mm/s")
        finite = [r for r in ratios if math.isfinite(r)]
        m = sum(finite) / len(finite)
        sd = math.sqrt(sum((r - m) ** 2 for r in finite) / (len(finite) - 1)) if len(finite) > 1 else float("nan")
        print(f"INFO  wet ({k}) over dry, time to depth: {m:.3g} +- {sd:.2g} (sd of {len(finite)} cores)")
finish()
PY
exit $fail
