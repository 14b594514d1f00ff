#!/bin/bash
# A sweep in shards: a job array whose tasks each evaluate every N-th point of the design
# into one --out on a shared file system (sweep.shardIofN.csv, each under its own lock),
# and a last job (afterok) that merges them: the unsharded command reads every shard's
# rows, computes none again, and writes sweep.csv, sweep.json and the plots, identical to
# an unsharded sweep's. A task that hit its time limit resumes when resubmitted alone
# (sbatch --array=I ...).
#   N=8; first=$(sbatch --parsable --array=1-$N scripts/slurm/sweep_shards.sbatch JOB OUT $N)
#   sbatch --dependency=afterok:$first --wrap "wormtune sweep JOB --out OUT"
#SBATCH --job-name=wormtune-sweep-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
job=${1:-configs/sweep/shc_gamma_zeta.yaml}
out=${2:-results/sweep/$(basename "$job" .yaml)}
shards=${3:-8}
wormtune sweep "$job" --out "$out" --shard "$SLURM_ARRAY_TASK_ID/$shards" --jobs "$SLURM_CPUS_PER_TASK"
