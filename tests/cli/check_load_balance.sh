#!/usr/bin/env bash
# Dynamic load balance on 2 ranks: a pile poured onto one end of a tray makes one rank
# busier; with re-partitioning on, the imbalance (max/mean work per rank) must be brought
# back under the threshold, and end lower than in the same run with re-partitioning off.
# Usage: check_load_balance.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -euo pipefail
pstac=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
rm -rf "$work"
mkdir -p "$work"
cd "$src/config"
for mode in on off; do
  threshold=1.15
  [[ $mode == off ]] && threshold=0
  timeout 400 "$mpiexec" --oversubscribe -n 2 "$pstac" load-balance-demo.ini --quiet \
    --set simulation.duration=0.5s --set insert.pour.count=1500 --set output.dir="$work/$mode" \
    --set parallel.balance_threshold=$threshold
done
python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
on = json.load(open(f"{work}/on/summary.json"))["decomposition"]
off = json.load(open(f"{work}/off/summary.json"))["decomposition"]
checks = [
    ("re-partitioned at least once", on["repartitions"] >= 1, on["repartitions"]),
    ("imbalance before a re-partition above the threshold 1.15", on["last_imbalance_before"] > 1.15,
     on["last_imbalance_before"]),
    ("imbalance after it below 1.05", on["last_imbalance_after"] < 1.05, on["last_imbalance_after"]),
    ("without re-partitioning the imbalance grows past 1.15", off["imbalance"] > 1.15, off["imbalance"]),
    ("final imbalance lower with re-partitioning", on["imbalance"] < off["imbalance"],
     f'{on["imbalance"]:.3f} vs {off["imbalance"]:.3f}'),
    ("no re-partition when switched off", off["repartitions"] == 0, off["repartitions"]),
]
ok = True
for what, passed, value in checks:
    print(f'{"PASS" if passed else "FAIL"}  {what}: {value}')
    ok = ok and passed
sys.exit(0 if ok else 1)
PY
