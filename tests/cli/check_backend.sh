#!/usr/bin/env bash
# [simulation] backend: with a GPU, backend = cuda runs there and agrees with backend = cpu on
# a short dense-bed run (kinetic energy within 1e-6 relative after 100 steps of free fall and
# first contacts); without one, backend = cuda stops with exit 2 and says why, and
# backend = auto runs on the CPU.
set -uo pipefail
pstac=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
cfg=$src/bench/dense_bed_20k_slider.ini
common=(--set simulation.duration=1e-3s --set output.progress_interval=0s)
"$pstac" "$cfg" "${common[@]}" --set simulation.backend=cuda --set output.dir="$work/cuda" >cuda.log 2>&1
rc=$?
field() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))[sys.argv[2]])" "$1" "$2"; }
if [[ $rc == 0 ]]; then
  "$pstac" "$cfg" "${common[@]}" --set simulation.backend=cpu --set output.dir="$work/cpu" >cpu.log 2>&1 || { cat cpu.log; exit 1; }
  [[ $(field cuda/summary.json backend) == cuda ]] || { echo "FAIL backend=cuda ran on $(field cuda/summary.json backend)"; exit 1; }
  [[ $(field cpu/summary.json backend) == cpu ]] || { echo "FAIL backend=cpu ran on $(field cpu/summary.json backend)"; exit 1; }
  ek_gpu=$(field cuda/summary.json final.kinetic_energy_J)
  ek_cpu=$(field cpu/summary.json final.kinetic_energy_J)
  /usr/bin/python3 -c "
import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); d = abs(a - b) / abs(b)
print(('PASS' if d <= 1e-6 else 'FAIL') + f'  backend cuda vs cpu: kinetic energy {a:.9e} vs {b:.9e}, rel. diff {d:.2e} (tolerance 1e-6)')
sys.exit(0 if d <= 1e-6 else 1)" "$ek_gpu" "$ek_cpu"
  exit $?
fi
if [[ $rc != 2 ]] || ! grep -Eq "backend = cuda: (no CUDA device is visible|this pstac was built without CUDA)" cuda.log; then
  echo "FAIL backend=cuda without a GPU: exit $rc, expected 2 and a reason"; cat cuda.log; exit 1
fi
"$pstac" "$cfg" "${common[@]}" --set simulation.duration=1e-4s --set output.dir="$work/auto" >auto.log 2>&1 || { cat auto.log; exit 1; }
[[ $(field auto/summary.json backend) == cpu ]] || { echo "FAIL backend=auto without a GPU did not run on the CPU"; exit 1; }
echo "PASS  no GPU: backend = cuda exits 2 with a reason, backend = auto runs on the CPU"
