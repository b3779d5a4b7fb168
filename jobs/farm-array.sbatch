#!/usr/bin/env bash
# One Slurm array task of a farm: runs the design point of its task id (1-based) and logs it
# in the farm's runs.tsv; jobs/farm-submit.sh submits the array and the gather after it.
#   sbatch --array=1-N -n RANKS jobs/farm-array.sbatch FARM.ini [pstac options]
#SBATCH --job-name=pstac-farm
#SBATCH --output=pstac-farm-%A_%a.out
#SBATCH --time=01:00:00
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
config=${1:?usage: sbatch --array=1-N jobs/farm-array.sbatch FARM.ini [pstac options]}
shift
if [[ $(id -u) -eq 0 ]]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
exec mpirun -n "${SLURM_NTASKS:-1}" "${PSTAC_EXE:-build/pstac}" "$config" \
  --set farm.only="${SLURM_ARRAY_TASK_ID:?not an array task}" "$@"
