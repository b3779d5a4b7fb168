#!/usr/bin/env bash
# A restart refuses a damaged checkpoint or one from another set-up, with a message naming the
# file, and writes nothing: a quickstart run writes a checkpoint; then
#  - 4 copies with 8 random bits flipped in the particle records (seeds 1-4),
#  - a copy whose time attribute is NaN,
#  - the intact checkpoint restarted into a domain its particles do not fit (a floor above
#    the beads poured so far),
# must each fail (non-zero exit) with the expected message. The intact one still restarts.
# usage: check_checkpoint_damage.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$(realpath "$1") src=$(realpath "$2") work=$3
rm -rf "$work" && mkdir -p "$work"
fail=0
run() { "$exe" -q "$src/config/quickstart.ini" --set simulation.duration=0.03s "$@"; }
expect_refusal() { # name, pattern, pstac arguments...
  local name=$1 pattern=$2
  shift 2
  run "$@" >"$work/last.log" 2>&1
  local rc=$?
  if [[ $rc != 0 ]] && grep -q -- "$pattern" "$work/last.log"; then
    echo "PASS  checkpoint: $name: refused (exit $rc): $(grep -m1 -- "$pattern" "$work/last.log" | cut -c1-150)"
  else
    echo "FAIL  checkpoint: $name: exit $rc, expected a message with '$pattern':"
    head -5 "$work/last.log"
    fail=1
  fi
}
run --set simulation.duration=0.02s --set output.dir="$work/a" || { echo "FAIL  first run"; exit 1; }
/usr/bin/python3 - "$work" <<'PY' || { echo "FAIL  could not damage the copies"; exit 1; }
import random, shutil, sys, h5py
work = sys.argv[1]
src = f"{work}/a/checkpoint.h5"
with h5py.File(src, "r") as f:
    d = f["records"]
    offset, nbytes = d.id.get_offset(), d.id.get_storage_size()
for seed in range(1, 5):
    dst = f"{work}/flipped{seed}.h5"
    shutil.copy(src, dst)
    rng = random.Random(seed)
    with open(dst, "r+b") as g:
        for _ in range(8):
            at = offset + rng.randrange(nbytes)
            g.seek(at)
            b = g.read(1)[0]
            g.seek(at)
            g.write(bytes([b ^ (1 << rng.randrange(8))]))
shutil.copy(src, f"{work}/nan_time.h5")
with h5py.File(f"{work}/nan_time.h5", "r+") as f:
    f.attrs["time"] = float("nan")
PY
for seed in 1 2 3 4; do
  expect_refusal "8 bits flipped (seed $seed)" "checksum does not match" \
    --set restart.from="$work/flipped$seed.h5" --set output.dir="$work/r$seed"
done
expect_refusal "time attribute NaN" "checksum does not match" \
  --set restart.from="$work/nan_time.h5" --set output.dir="$work/rn"
expect_refusal "another set-up (the domain's floor raised to 20 mm)" "from another set-up" \
  --set domain.lo=-60mm,-60mm,20mm --set insert.pour.base=0,0,21mm \
  --set restart.from="$work/a/checkpoint.h5" --set output.dir="$work/rd"
if run --set restart.from="$work/a/checkpoint.h5" --set output.dir="$work/ok" >"$work/ok.log" 2>&1; then
  echo "PASS  checkpoint: the intact file restarts"
else
  echo "FAIL  checkpoint: the intact file does not restart:"
  head -5 "$work/ok.log"
  fail=1
fi
exit $fail
