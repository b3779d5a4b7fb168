#!/usr/bin/env bash
# Kill and resume: a 2-rank quickstart run writing checkpoints is killed with SIGKILL on one
# rank. Every rank must be gone within 30 s (no hang), the last checkpoint must be whole (a
# restart reads it, checksum included), and the run restarted from it to t = 0.3 s must end
# with exactly the particles of an uninterrupted run to 0.3 s (positions, velocities and spins
# equal bit for bit, by particle id).
# usage: check_kill_resume.sh PSTAC_EXE SOURCE_DIR WORK_DIR   (PSTAC_MPIEXEC: mpirun)
set -uo pipefail
exe=$(realpath "$1") src=$(realpath "$2") work=$(realpath -m "$3")
mpiexec=${PSTAC_MPIEXEC:-mpirun}
rm -rf "$work" && mkdir -p "$work"
run() { "$mpiexec" --oversubscribe -n 2 "$exe" -q "$src/config/quickstart.ini" "$@"; }
common=(--set output.snapshot_interval=0 --set output.checkpoint_interval=0.05s)

run "${common[@]}" --set simulation.duration=0.3s --set output.dir="$work/whole" ||
  { echo "FAIL  the uninterrupted run failed"; exit 1; }

run "${common[@]}" --set simulation.duration=20s --set output.dir="$work/killed" \
  >"$work/killed.log" 2>&1 &
launcher=$!
for _ in $(seq 600); do
  [[ -f "$work/killed/checkpoint.h5" ]] && break
  sleep 0.05
done
victim=$(pgrep -f -- "^$exe -q .*output.dir=$work/killed" | tail -1) # a rank, not mpirun
if [[ ! -f "$work/killed/checkpoint.h5" || -z "$victim" ]]; then
  echo "FAIL  no checkpoint or no rank to kill"
  kill "$launcher" 2>/dev/null
  exit 1
fi
kill -KILL "$victim"
ended=0
for _ in $(seq 300); do
  if ! kill -0 "$launcher" 2>/dev/null; then ended=1; break; fi
  sleep 0.1
done
left=$(pgrep -f -- "output.dir=$work/killed" | wc -l)
if [[ $ended != 1 || $left != 0 ]]; then
  echo "FAIL  kill: $left processes still running 30 s after SIGKILL of one rank (a hang)"
  pkill -KILL -f -- "output.dir=$work/killed"
  exit 1
fi
echo "PASS  kill: every rank ended after SIGKILL of rank pid $victim"

cp "$work/killed/checkpoint.h5" "$work/from.h5"
run "${common[@]}" --set simulation.duration=0.3s --set restart.from="$work/from.h5" \
  --set output.dir="$work/resumed" >"$work/resumed.log" 2>&1 ||
  { echo "FAIL  the restart from the killed run's checkpoint failed:"; tail -5 "$work/resumed.log"; exit 1; }
echo "PASS  the killed run's last checkpoint is whole: the restart read it"

/usr/bin/python3 - "$work" <<'PY'
import glob, json, sys
import h5py, numpy as np
work = sys.argv[1]
def last(run):
    s = json.load(open(f"{work}/{run}/summary.json"))
    snap = sorted(glob.glob(f"{work}/{run}/snapshots/particles_*.h5"))[-1]
    with h5py.File(snap) as f:
        order = np.argsort(f["id"][:])
        return s, {k: f[k][:][order] for k in ("id", "position", "velocity", "angular_velocity")}
(sw, w), (sr, r) = last("whole"), last("resumed")
checks = [
    (f"both end at step {sw['steps']} (resumed: {sr['steps']})", sw["steps"] == sr["steps"]),
    (f"the same {len(w['id'])} particles", np.array_equal(w["id"], r["id"])),
]
for k in ("position", "velocity", "angular_velocity"):
    same = w[k].shape == r[k].shape and np.array_equal(w[k], r[k])
    diff = float(np.max(np.abs(w[k] - r[k]))) if w[k].shape == r[k].shape else float("nan")
    checks.append((f"{k} equal bit for bit (max difference {diff:.3g})", same))
for name, ok in checks:
    print(("PASS" if ok else "FAIL") + "  resume: " + name)
sys.exit(0 if all(ok for _, ok in checks) else 1)
PY
