#!/usr/bin/env bash
# Submits a farm to Slurm: one array task per design point (jobs/farm-array.sbatch), then a
# gather job that starts when every task has ended, successful or not (afterany), and writes
# results.csv (jobs/farm-gather.sbatch). Jobs run in the current directory (their .out files
# land there). Prints the two job ids.
#   jobs/farm-submit.sh FARM.ini [RANKS_PER_POINT] [extra sbatch options for the array]
#   PSTAC_EXE: the pstac to run (default: build/pstac of this checkout)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
config=${1:?usage: jobs/farm-submit.sh FARM.ini [RANKS_PER_POINT] [sbatch options]}
ranks=${2:-1}
shift $(($# >= 2 ? 2 : 1))
export PSTAC_EXE=${PSTAC_EXE:-$root/build/pstac}
points=$("$PSTAC_EXE" "$config" --check | grep -c '^  point ' || true)
if [[ $points -lt 1 ]]; then
  echo "farm-submit: $config lists no design points (pstac --check)" >&2
  exit 2
fi
array=$(sbatch --parsable --export=ALL --array=1-"$points" -n "$ranks" "$@" \
  "$root/jobs/farm-array.sbatch" "$config")
gather=$(sbatch --parsable --export=ALL --dependency=afterany:"$array" \
  "$root/jobs/farm-gather.sbatch" "$config")
echo "farm-submit: $points points: array job $array, gather job $gather"
