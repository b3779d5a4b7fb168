#!/usr/bin/env bash
# Spreading from the command line, in three parts named by the work folder's name (so ctest
# runs them side by side, each under its own timeout; single-rank runs where the check allows,
# since a 2-rank run slows 4-fold on a loaded machine):
#   spreading_example: config/spreading-roller.ini writes its metrics, height maps and plots;
#   spreading_piston:  the dosing-piston example delivers its dose to the sampling region;
#   spreading_ranks:   a shorter pass gives the same layer bit for bit on 1 and 2 ranks (the
#                      spreader's motion is prescribed, nothing depends on a sum over ranks).
# Usage: check_spreading.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
part=$(basename "$work")
mpiexec=${PSTAC_MPIEXEC:-mpirun}
python=${PSTAC_PYTHON:-/usr/bin/python3}
rm -rf "$work"
mkdir -p "$work"
cd "$src/config"
case $part in
spreading_example)
  timeout 900 "$pstac" spreading-roller.ini --set output.dir="$work/example" | tail -4 ;;
spreading_piston)
  timeout 900 "$pstac" spreading-piston.ini --quiet --set spreading.end_x=15mm \
    --set spreading.sample_x1=13mm --set output.dir="$work/piston" ;;
spreading_ranks)
  for n in 1 2; do
    timeout 900 "$mpiexec" --oversubscribe -n $n "$pstac" spreading-roller.ini --quiet \
      --set spreading.end_x=11mm --set spreading.sample_x0=8mm --set spreading.sample_x1=10mm \
      --set insert.heap.count=600 --set spreading.start_time=0.05s --set output.dir="$work/np$n"
  done ;;
*) echo "check_spreading.sh: unknown part $part" >&2; exit 2 ;;
esac
"$python" - "$work" "$part" <<'PY'
import json, math, os, sys
work, part = sys.argv[1], sys.argv[2]
ok = True
def check(cond, what):
    global ok
    print(("PASS  " if cond else "FAIL  ") + what)
    ok = ok and cond
if part == "spreading_example":
    ex = json.load(open(f"{work}/example/summary.json"))
    L = ex["layer"]
    for k in ("thk_avg_m", "mass_kg", "throughput_m2_per_s", "roughness_m", "porosity", "coverage"):
        check(isinstance(L[k], float) and math.isfinite(L[k]), f"example: layer.{k} = {L[k]:.4g}")
    check(0.5 < L["coverage"] <= 1.0, "example: most of the sampling region is covered")
    check(0.0 < L["porosity"] < 0.8, "example: a porosity between 0 and 0.8")
    # The set point is 500 um: the layer is thicker than half a particle and not above the gap
    # by more than the substrate's roughness.
    check(250e-6 * 0.5 < L["thk_avg_m"] < 500e-6 + 3 * 46e-6, "example: thk between d/2 and the gap")
    check(abs(ex["substrate"]["sq_measured_m"] - 46e-6) < 1e-12, "example: substrate Sq = 46 um")
    for f in ("heightmap_before.csv", "heightmap_after.csv", "layer_particles.csv", "timeseries.csv"):
        check(os.path.getsize(f"{work}/example/{f}") > 0, f"example: {f} written")
elif part == "spreading_piston":
    P = json.load(open(f"{work}/piston/summary.json"))["layer"]
    check(P["coverage"] > 0.5 and P["thk_avg_m"] > 125e-6,
          f"piston: the dose reaches the sampling region (coverage {P['coverage']:.2f}, thk "
          f"{P['thk_avg_m'] * 1e6:.0f} um)")
else:
    a = json.load(open(f"{work}/np1/summary.json"))["layer"]
    b = json.load(open(f"{work}/np2/summary.json"))["layer"]
    check(a == b, f"1 and 2 ranks: the same layer bit for bit (thk {a['thk_avg_m']:.6g} m, "
                  f"{a['particles']} particles)")
sys.exit(0 if ok else 1)
PY
if [ "$part" = spreading_example ] && "$python" -c "import matplotlib" 2>/dev/null; then
  "$python" "$src/scripts/plot_spreading.py" "$work/example"
  for p in heightmap side force; do
    [ -s "$work/example/spreading_$p.png" ] || { echo "FAIL  no spreading_$p.png"; exit 1; }
  done
  echo "PASS  plots written"
fi
