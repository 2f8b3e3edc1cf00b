#!/bin/bash
# docs/slurm_sweep.sh -- a ballast parameter sweep larger than one allocation, as a Slurm job
# array (docs/mpi.md).  Each array task runs its share of the study's cases
# (BALLAST_STUDY_SHARD=k/n: case i when (i-1) % n == k), stores them in OUTDIR/cases/ and
# exits; the merge job, started when every task has succeeded, finds every case kept and
# writes summary.csv, the plots and report.md -- the same files as one serial run.
#
#   sbatch docs/slurm_sweep.sh examples/bridge_approach_study.lua /scratch/$USER/bridge
#
# OUTDIR must be on a file system every node sees.  A task that fails can be resubmitted
# alone (sbatch --array=<k> ...): finished cases are kept and skipped.
#SBATCH --job-name=ballast-sweep
#SBATCH --array=0-15
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --mem=8G
#SBATCH --time=02:00:00
set -euo pipefail
SCRIPT=${1:?usage: sbatch docs/slurm_sweep.sh SCRIPT.lua OUTDIR [script options]}
OUT=${2:?usage: sbatch docs/slurm_sweep.sh SCRIPT.lua OUTDIR [script options]}
shift 2
BALLAST=${BALLAST:-ballast}

if [ -n "${SLURM_ARRAY_TASK_ID:-}" ] && [ -z "${BALLAST_MERGE:-}" ]; then
  N=$(( SLURM_ARRAY_TASK_MAX - SLURM_ARRAY_TASK_MIN + 1 ))
  K=$(( SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN ))
  export OPENBLAS_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
  BALLAST_STUDY_SHARD="$K/$N" "$BALLAST" -q "$SCRIPT" "$OUT" "$@"
  # the last task to start queues the merge after the whole array
  if [ "$SLURM_ARRAY_TASK_ID" = "$SLURM_ARRAY_TASK_MAX" ]; then
    sbatch --dependency=afterok:"$SLURM_ARRAY_JOB_ID" --array=0 --export=ALL,BALLAST_MERGE=1 \
           --job-name=ballast-merge "$0" "$SCRIPT" "$OUT" "$@"
  fi
else
  "$BALLAST" "$SCRIPT" "$OUT" "$@"     # merge: every case is kept, summary + report written
fi
