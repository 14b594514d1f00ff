#!/bin/bash
# A sweep in shards: a job array whose tasks each evaluate every N-th point of the design
# into one --out on a shared file system (sweep.shardIofN.csv, each under its own lock),
# and a last job (afterok) that merges them: the unsharded command reads every shard's
# rows, computes none again, and writes sweep.csv, sweep.json and the plots, identical to
# an unsharded sweep's. The array's task ids are the shards, 1-based (--array=1-N):
#   N=8; first=$(sbatch --parsable --array=1-$N scripts/slurm/sweep_shards.sbatch JOB OUT $N)
#   first=${first%%;*}   # --parsable prints "id;cluster" on a multi-cluster setup
#   sbatch --dependency=afterok:$first --kill-on-invalid-dep=yes --wrap "wormtune sweep JOB --out OUT"
# A task that failed or hit its time limit resumes when resubmitted alone (sbatch
# --array=I ...), but the merge's afterok can then never be met: --kill-on-invalid-dep=yes
# has Slurm cancel the merge; without it the merge stays pending forever (squeue's reason:
# DependencyNeverSatisfied): scancel it. Either way submit the merge again, afterok on the
# resubmitted task's job id.
# OUT defaults to runs/sweep/NAME under the submit directory, outside the clone's committed
# results/ (OUT=results/sweep/NAME rewrites the committed files).
#SBATCH --job-name=wormtune-sweep-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=4
#SBATCH --time=01:00:00
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
job=${1:-configs/sweep/shc_gamma_zeta.yaml}
out=${2:-${SLURM_SUBMIT_DIR:-$PWD}/runs/sweep/$(basename "$job" .yaml)}
shards=${3:-8}
task=${SLURM_ARRAY_TASK_ID:-}
if ! [[ $task =~ ^[1-9][0-9]*$ ]] || ((task > shards)); then
  echo "error: $(basename "$0") is a job array's task, its id the shard, 1 to $shards:" \
       "submit it with sbatch --array=1-$shards (SLURM_ARRAY_TASK_ID is '${task:-unset}')" >&2
  exit 2
fi
wormtune sweep "$job" --out "$out" --shard "$task/$shards" --jobs "$SLURM_CPUS_PER_TASK"
