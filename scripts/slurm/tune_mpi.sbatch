#!/bin/bash
# A tuning job on an MPI allocation: rank 0 runs the optimiser and writes every file, all
# ranks simulate (docs/cluster.md). Resubmitting the same script resumes from
# evaluations.csv, so a job that hit its time limit goes on where it stopped.
#   sbatch scripts/slurm/tune_mpi.sbatch [JOB.yaml] [OUT]
# Ranks: the shipped shc_c searches with cmaes, whose generations go to the pool whole (10
# points x 4 scenarios x 5 seeds = 200 runs: 10 rounds at 20 ranks), then polishes with
# COBYLA, one point (20 runs) at a time: 20 ranks keep both busy (modelled efficiency 0.89;
# at 32, 0.73). The robust_*.yaml jobs (generations of 128-160 runs, no polish): 16-32.
# More ranks idle; run independent seeds instead (tune_seeds.sbatch).
#SBATCH --job-name=wormtune-tune
#SBATCH --ntasks=20              # ranks (see above)
#SBATCH --cpus-per-task=1        # threads per rank (--jobs)
#SBATCH --time=02:00:00
#SBATCH --output=%x-%j.log
set -euo pipefail
job=${1:-configs/tune/shc_c.yaml}
# OUT defaults to runs/tune/NAME under the submit directory, outside the clone's committed
# results/ (OUT=results/tune/NAME rewrites the committed files).
out=${2:-${SLURM_SUBMIT_DIR:-$PWD}/runs/tune/$(basename "$job" .yaml)}
# From Slurm 22.05 srun does not inherit --cpus-per-task: each rank gets its --jobs cores.
export SRUN_CPUS_PER_TASK=$SLURM_CPUS_PER_TASK
# Run from the repository root (the plot script is found from there). A run's time limit is
# the job's run_time_limit_s (default 600 s); --run-time-limit S here would override it.
srun --mpi=pmix wormtune tune "$job" --out "$out" --jobs "$SLURM_CPUS_PER_TASK"
# Where srun lacks PMIx: mpirun -np "$SLURM_NTASKS" wormtune tune ... (Open MPI reads the allocation).
