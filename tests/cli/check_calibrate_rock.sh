#!/usr/bin/env bash
# The rock calibration study (issue 18): calibrate_rock on the small soft core
# (config/point-load.ini, P = 0.090 N at its own strengths) for a failure load of 0.12 N within
# 5 %, on 2 ranks (about 50 s): the study converges, its response is within the tolerance, the
# avatar's strengths are the factor times the core's, and the avatar's own test (a fresh core
# made and bonded with the calibrated strengths) fails within 10 % of the target (core-to-core
# scatter of this avatar is 6-14 %; here the grains are the same, the bonds broken while making
# it may differ). (A target outside the bracket: tests/unit/studies/test_bracket_search.cpp.)
# Usage: check_calibrate_rock.sh PSTAC_EXE SOURCE_DIR WORK_DIR
set -uo pipefail
exe=$1 src=$2 work=$3
mpiexec=${PSTAC_MPIEXEC:-mpirun}
py=${PSTAC_PYTHON:-/usr/bin/python3}
export PYTHONPATH="$src/tests/cli${PYTHONPATH:+:$PYTHONPATH}" # checks.py
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail=0
cat >study.ini <<INI
[run]
scenario = calibrate_rock
[calibrate_rock]
point_load = $src/config/point-load.ini
target_load = 0.12N
tolerance = 0.05
[output]
dir = $work/study
INI
"$mpiexec" --oversubscribe -n 2 "$exe" study.ini >study.log 2>&1
rc=$?
[[ $rc == 0 ]] && echo "PASS  calibrate_rock exited 0" ||
  { echo "FAIL  calibrate_rock exited $rc: $(tail -3 study.log)"; fail=1; }
"$mpiexec" --oversubscribe -n 2 "$exe" study/point-load-avatar.ini >avatar.log 2>&1 ||
  { echo "FAIL  the avatar's test: $(tail -3 avatar.log)"; fail=1; }
"$py" - <<'PY' || fail=1
import json, re
from checks import check, finish
c = json.load(open("study/calibration.json"))
check(c["converged"], f"converged after {c['evaluations']} trials: {c['message']}")
err = c["response"] / 0.12 - 1.0
check(abs(err) <= 0.05, f"P {c['response']:.4g} N against 0.12 N ({err:+.1%}, tolerance 5 %)")
text = open("study/bonds.ini").read()
got = [float(v) for v in re.findall(r"^(?:tensile|shear)_strength = ([0-9.e+-]+)", text, re.M)]
check(len(got) == 2 and all(abs(v / (c["factor"] * 2000.0) - 1) < 1e-5 for v in got),
      f"bonds.ini: both strengths {got} = factor {c['factor']:.5g} x 2000 Pa")
check(c["cost"]["time_step_s"] > 0 and c["cost"]["core_steps"] > 0,
      f"the avatar's cost: dt {c['cost']['time_step_s']:.3g} s, {c['cost']['core_steps']} steps "
      f"to make and test a core")
a = json.load(open("study/avatar-test/summary.json"))["point_load"]
err = a["failure_load_N"] / 0.12 - 1.0
check(a["failed"] and abs(err) <= 0.10,
      f"the avatar's own test: P {a['failure_load_N']:.4g} N ({err:+.1%}, tolerance 10 %)")
finish()
PY
exit $fail
