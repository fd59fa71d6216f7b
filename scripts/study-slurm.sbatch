#!/usr/bin/env bash
# A study as a Slurm job array: task i of N runs shard i/N into OUT/shard-i.
#
#   jobid=$(sbatch --parsable --array=1-16 scripts/study-slurm.sbatch STUDY.yaml OUT)
#   sbatch --dependency=afterok:$jobid --wrap "locstudio-batch study merge OUT/shard-{1..16} --out OUT/merged"
#
# Every node must see STUDY.yaml, its projects and OUT at the same paths and
# have locstudio-batch ($LOCSTUDIO_BATCH, default: locstudio-batch on PATH).
# A task that was preempted or timed out resumes from its rows.jsonl when it
# runs again (sbatch --requeue, or the same command). With
# LOCSTUDIO_DRY_RUN=1 a task prints the command it would run instead.
#SBATCH --job-name=locstudio-study
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=04:00:00
#SBATCH --output=locstudio-study-%A_%a.out
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: sbatch --array=1-N $0 STUDY.yaml OUT" >&2
  exit 2
fi
study=$1 out=$2
i=${SLURM_ARRAY_TASK_ID:?run it as a job array: sbatch --array=1-N}
n=${SLURM_ARRAY_TASK_COUNT:?run it as a job array: sbatch --array=1-N}
if [ "${SLURM_ARRAY_TASK_MIN:-1}" != 1 ] || [ "${SLURM_ARRAY_TASK_MAX:-$n}" != "$n" ]; then
  echo "$0: the array must be 1-N (each task is shard i of N)" >&2
  exit 2
fi
cmd=("${LOCSTUDIO_BATCH:-locstudio-batch}" study "$study" --out "$out/shard-$i" --shard "$i/$n"
     --jobs "${SLURM_CPUS_PER_TASK:-1}")
if [ "${LOCSTUDIO_DRY_RUN:-0}" = 1 ]; then
  printf '%q ' "${cmd[@]}"
  echo
  exit 0
fi
mkdir -p "$out"
exec "${cmd[@]}"
