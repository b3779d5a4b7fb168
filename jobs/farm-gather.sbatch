#!/usr/bin/env bash
# The gather of a farm run as a Slurm array: runs nothing, writes results.csv and farm.json
# from the runs the array tasks logged (points that no task finished are 'missing', exit 3).
#   sbatch --dependency=afterany:ARRAY_JOB_ID jobs/farm-gather.sbatch FARM.ini [pstac options]
#SBATCH --job-name=pstac-farm-gather
#SBATCH --output=pstac-farm-gather-%j.out
#SBATCH --time=00:10:00
#SBATCH --ntasks=1
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
config=${1:?usage: sbatch jobs/farm-gather.sbatch FARM.ini [pstac options]}
shift
if [[ $(id -u) -eq 0 ]]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
exec "${PSTAC_EXE:-build/pstac}" "$config" --set farm.gather=true "$@"
