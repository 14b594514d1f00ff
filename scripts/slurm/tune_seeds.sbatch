#!/bin/bash
# Independent optimiser seeds: a job array, one tuning job per algorithm.seed (the task id),
# each into its own OUT/NAME_seedK (compare them with `wormtune compare OUT/*`); options after
# OUT go to wormtune tune. Resubmitting a task (--array=K) resumes its seed.
#   sbatch --array=1-10 scripts/slurm/tune_seeds.sbatch [JOB.yaml] [OUT] [OPTIONS...]
# OUT defaults to runs/tune under the submit directory, outside the clone's committed
# results/ (OUT=results/tune writes beside the committed tunings).
#SBATCH --job-name=wormtune-seeds
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=8
#SBATCH --time=04:00:00
#SBATCH --output=%x-%A_%a.log
set -euo pipefail
job=${1:-configs/tune/shc_c.yaml}
out=${2:-${SLURM_SUBMIT_DIR:-$PWD}/runs/tune}
seed=${SLURM_ARRAY_TASK_ID:-}
if ! [[ $seed =~ ^[0-9]+$ ]]; then
  echo "error: $(basename "$0") is a job array's task, its id the optimiser's seed: submit it" \
       "with sbatch --array=1-10 (SLURM_ARRAY_TASK_ID is '${seed:-unset}')" >&2
  exit 2
fi
wormtune tune "$job" --set algorithm.seed="$seed" --out "$out/$(basename "$job" .yaml)_seed$seed" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" "${@:3}"
