#!/bin/bash
# One shard of a binsynth dataset per array task, every task writing into the same folder:
#   sbatch --array=0-15 scripts/slurm/generate.sbatch CONFIG.yaml OUT_DIR
# Task i runs `binsynth generate --shard i/N` (N = the array's task count), so the ids must run
# 0..N-1 (a %limit is fine: --array=0-15%4). Scenes are claimed with locks: a task that dies is
# simply resubmitted (or the whole array again: complete scenes are skipped). The task that
# completes the last scene writes coco_annotations.json; scripts/slurm/submit also queues
# finalize.sbatch after the array. Set BINSYNTH to the binary if it is not on PATH.
#SBATCH --job-name=binsynth-generate
#SBATCH --cpus-per-task=2
#SBATCH --output=binsynth-%A_%a.log
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: sbatch --array=0-(N-1) $0 CONFIG.yaml OUT_DIR" >&2; exit 2; }
: "${SLURM_ARRAY_TASK_ID:?run as an array job (sbatch --array=0-N)}"
count=${SLURM_ARRAY_TASK_COUNT:-$(( ${SLURM_ARRAY_TASK_MAX:?} + 1 ))}
exec "${BINSYNTH:-binsynth}" --threads "${SLURM_CPUS_PER_TASK:-0}" generate "$1" --out "$2" \
  --shard "$SLURM_ARRAY_TASK_ID/$count" --progress log
