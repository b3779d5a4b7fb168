#!/usr/bin/env bash
# pstac --check builds what a run builds, short of stepping, and writes nothing: it must refuse
# set-ups whose errors show only once the model is built (a missing contact pair, a pour
# outside the domain, a missing STL, a damaged restart file), print the derived time step of a
# good one, and leave its output folder uncreated.
# usage: check_check_builds.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$(realpath "$1") src=$(realpath "$2") work=$3
rm -rf "$work" && mkdir -p "$work"
fail=0
for name in missing_pair pour_outside_domain missing_stl unstable_timestep; do
  "$exe" "$src/tests/bad_config/$name.ini" --check >"$work/$name.log" 2>&1
  rc=$?
  pattern=$(grep -v '^#' "$src/tests/bad_config/$name.expect" | head -1)
  if [[ $rc != 0 ]] && grep -Eq -- "$pattern" "$work/$name.log"; then
    echo "PASS  --check refuses $name (exit $rc)"
  else
    echo "FAIL  --check on $name: exit $rc, expected '$pattern'"
    tail -3 "$work/$name.log"
    fail=1
  fi
done
head -c 2000 /dev/urandom >"$work/noise.h5"
"$exe" "$src/config/quickstart.ini" --check --set restart.from="$work/noise.h5" >"$work/restart.log" 2>&1
rc=$?
if [[ $rc != 0 ]] && grep -q "\[restart\] from" "$work/restart.log"; then
  echo "PASS  --check refuses a restart file that is not a checkpoint (exit $rc)"
else
  echo "FAIL  --check on a bad restart file: exit $rc"
  fail=1
fi
"$exe" "$src/config/quickstart.ini" --check --set output.dir="$work/never" >"$work/good.log" 2>&1
rc=$?
if [[ $rc == 0 ]] && grep -q "pstac: check: dt = .* steps to t = 6 s" "$work/good.log" &&
  [[ ! -e "$work/never" ]]; then
  echo "PASS  --check on the quickstart: $(grep 'pstac: check:' "$work/good.log")"
else
  echo "FAIL  --check on the quickstart: exit $rc, output folder created: $([[ -e $work/never ]] && echo yes || echo no)"
  tail -3 "$work/good.log"
  fail=1
fi
exit $fail
