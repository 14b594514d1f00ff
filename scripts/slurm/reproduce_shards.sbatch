#!/bin/bash
# A plan in shards: a job array whose tasks each run every N-th run of the plan into one
# --out on a shared file system, and a last job (afterok) that assembles the comparison
# (the unsharded command finds every run done and runs only the fitted entries).
#   N=8; first=$(sbatch --parsable --array=1-$N scripts/slurm/reproduce_shards.sbatch PLAN OUT $N)
#   sbatch --dependency=afterok:$first --wrap "wormtune reproduce PLAN --out OUT"
#SBATCH --job-name=wormtune-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
plan=${1:-configs/paper_reproduce.yaml}
out=${2:-results/reproduce}
shards=${3:-8}
wormtune reproduce "$plan" --out "$out" --shard "$SLURM_ARRAY_TASK_ID/$shards" --jobs "$SLURM_CPUS_PER_TASK"
