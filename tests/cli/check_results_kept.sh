#!/usr/bin/env bash
# A run that fails at start-up leaves the earlier results of its output folder alone, and a
# restart may not read from the folder it would overwrite, however the path is written:
#  1. a finished quickstart run into a/;
#  2. the same output folder, asked for backend = cuda where the run cannot have it (no GPU,
#     no CUDA build, or a pour with history springs on a mesh: exit non-zero in every case),
#     and a restart from a corrupt file: each must fail and leave a/timeseries.csv as it was;
#  3. restart.from = checkpoint.h5 with output.dir = . (run inside a/): refused, and the
#     checkpoint is unchanged.
# usage: check_results_kept.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$(realpath "$1") src=$(realpath "$2") work=$3
rm -rf "$work" && mkdir -p "$work"
fail=0
check() { # name, condition (0 = true)
  if [[ $2 == 0 ]]; then echo "PASS  results kept: $1"; else echo "FAIL  results kept: $1"; fail=1; fi
}
"$exe" -q "$src/config/quickstart.ini" --set simulation.duration=0.01s --set output.dir="$work/a" ||
  { echo "FAIL  the first run failed"; exit 1; }
before=$(md5sum <"$work/a/timeseries.csv")
ck_before=$(md5sum <"$work/a/checkpoint.h5")

CUDA_VISIBLE_DEVICES= "$exe" -q "$src/config/quickstart.ini" --set simulation.duration=0.01s \
  --set simulation.backend=cuda --set output.dir="$work/a" >"$work/cuda.log" 2>&1
rc=$?
check "backend = cuda without a GPU fails (exit $rc)" $((rc == 0))
check "... and leaves timeseries.csv as it was" "$([[ $(md5sum <"$work/a/timeseries.csv") == "$before" ]]; echo $?)"

head -c 3000 "$work/a/checkpoint.h5" >"$work/broken.h5"
"$exe" -q "$src/config/quickstart.ini" --set simulation.duration=0.02s \
  --set restart.from="$work/broken.h5" --set output.dir="$work/a" >"$work/broken.log" 2>&1
rc=$?
check "a restart from a truncated checkpoint fails (exit $rc)" $((rc == 0))
check "... and leaves timeseries.csv as it was" "$([[ $(md5sum <"$work/a/timeseries.csv") == "$before" ]]; echo $?)"

(cd "$work/a" && "$exe" -q "$src/config/quickstart.ini" --set simulation.duration=0.02s \
  --set restart.from=checkpoint.h5 --set output.dir=. >"$work/bare.log" 2>&1)
rc=$?
check "restart.from = checkpoint.h5 with output.dir = . is refused (exit $rc)" $((rc == 0))
grep -q "which the restarted run would overwrite" "$work/bare.log"
check "... with a message saying why" $?
check "... and the checkpoint is unchanged" "$([[ $(md5sum <"$work/a/checkpoint.h5") == "$ck_before" ]]; echo $?)"
check "... and timeseries.csv too" "$([[ $(md5sum <"$work/a/timeseries.csv") == "$before" ]]; echo $?)"
exit $fail
