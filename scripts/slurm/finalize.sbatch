#!/bin/bash
# After the array (scripts/slurm/submit queues it with --dependency=afterok): writes
# coco_annotations.json if no task did, then checks the whole dataset.
#   sbatch --dependency=afterok:ARRAY_JOB_ID scripts/slurm/finalize.sbatch OUT_DIR
#SBATCH --job-name=binsynth-finalize
#SBATCH --cpus-per-task=2
#SBATCH --output=binsynth-%j-finalize.log
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: sbatch $0 OUT_DIR" >&2; exit 2; }
"${BINSYNTH:-binsynth}" finalize "$1"
exec "${BINSYNTH:-binsynth}" --threads "${SLURM_CPUS_PER_TASK:-0}" validate "$1"
