#!/bin/bash
# Independent optimiser seeds: a job array, one tuning job per algorithm.seed, each into
# its own --out (compare them with `wormtune compare results/tune`).
#   sbatch --array=1-10 scripts/slurm/tune_seeds.sbatch [JOB.yaml]
#SBATCH --job-name=wormtune-seeds
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
job=${1:-configs/tune/shc_c.yaml}
seed=$SLURM_ARRAY_TASK_ID
wormtune tune "$job" --set algorithm.seed="$seed" --out "results/tune/$(basename "$job" .yaml)_seed$seed" \
  --jobs "$SLURM_CPUS_PER_TASK"
