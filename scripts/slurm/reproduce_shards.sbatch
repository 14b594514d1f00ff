#!/bin/bash
# A plan in shards: a job array whose tasks each run every N-th run of the plan into one
# --out on a shared file system, and a last job (afterok) that assembles the comparison
# (the unsharded command finds every run done and runs only the fitted entries).
# The array's task ids are the shards, 1-based (--array=1-N):
#   N=8; first=$(sbatch --parsable --array=1-$N scripts/slurm/reproduce_shards.sbatch PLAN OUT $N)
#   first=${first%%;*}   # --parsable prints "id;cluster" on a multi-cluster setup
#   sbatch --dependency=afterok:$first --kill-on-invalid-dep=yes --wrap "wormtune reproduce PLAN --out OUT"
# A failed task resumes when resubmitted alone (sbatch --array=I ...); the merge's afterok
# can then never be met (without --kill-on-invalid-dep=yes it stays pending forever:
# scancel it): submit the merge again, afterok on the resubmitted task's job id.
# OUT defaults to runs/reproduce under the submit directory, outside the clone's committed
# results/ (OUT=results/reproduce rewrites the committed files).
#SBATCH --job-name=wormtune-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
plan=${1:-configs/paper_reproduce.yaml}
out=${2:-${SLURM_SUBMIT_DIR:-$PWD}/runs/reproduce}
shards=${3:-8}
task=${SLURM_ARRAY_TASK_ID:?is unset: submit this script as a job array, sbatch --array=1-$shards}
wormtune reproduce "$plan" --out "$out" --shard "$task/$shards" --jobs "$SLURM_CPUS_PER_TASK"
