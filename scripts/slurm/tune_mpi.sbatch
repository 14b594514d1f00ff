#!/bin/bash
# A tuning job on an MPI allocation: rank 0 runs NLopt and writes every file, the other
# ranks simulate each evaluation's runs (docs/cluster.md). Resubmitting the same script
# resumes from evaluations.csv, so a job that hit its time limit goes on where it stopped.
#   sbatch scripts/slurm/tune_mpi.sbatch [JOB.yaml] [OUT]
#SBATCH --job-name=wormtune-tune
#SBATCH --ntasks=20              # ranks; an evaluation of shc_c has 20 runs (4 scenarios x 5 seeds)
#SBATCH --cpus-per-task=1        # threads per rank (--jobs)
#SBATCH --time=02:00:00
#SBATCH --output=%x-%j.log
set -euo pipefail
job=${1:-configs/tune/shc_c.yaml}
out=${2:-results/tune/$(basename "$job" .yaml)}
# Run from the repository root (the plot script is found from there).
srun --mpi=pmix wormtune tune "$job" --out "$out" --jobs "$SLURM_CPUS_PER_TASK" --run-time-limit 600
# Where srun lacks PMIx: mpirun -np "$SLURM_NTASKS" wormtune tune ... (Open MPI reads the allocation).
