#!/bin/bash
# The study as a Slurm job array: task i runs the jobs whose index is i mod N
# (N = the array's size) into runs.shard-i-of-N.jsonl. Submit from the
# repository's root, after building the release preset:
#
#   sbatch tools/slurm/study-array.sbatch                   # --full, 50 shards
#   sbatch --array=0-2 --export=ALL,NNCD_STUDY_ARGS=--tiny tools/slurm/study-array.sbatch
#
# then tools/slurm/study-merge.sbatch once every task is done (README,
# "Running the study on a cluster"). A task stopped by its time limit or a
# preemption resumes where it stopped when run again (tools/study.py keeps
# the finished jobs of its shard file).
#
# Environment: NNCD_STUDY_ARGS (default --full: the study's mode and
# options), NNCD_STUDY_OUT (default results/study).
#SBATCH --job-name=nncd-study
#SBATCH --array=0-49
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --requeue
set -euo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
: "${SLURM_ARRAY_TASK_ID:?run as a Slurm array task (sbatch tools/slurm/study-array.sbatch)}"
# The shard count is the array's size: tasks 0 .. N-1 of an array --array=0-(N-1).
shards=${SLURM_ARRAY_TASK_COUNT:-$((SLURM_ARRAY_TASK_MAX + 1))}
# shellcheck disable=SC2086  # NNCD_STUDY_ARGS is a list of options
exec /usr/bin/python3 tools/study.py ${NNCD_STUDY_ARGS:---full} --shard "$SLURM_ARRAY_TASK_ID/$shards" \
  --out "${NNCD_STUDY_OUT:-results/study}"
