#!/usr/bin/env bash
# Issue 19, item 7: the evidence for the shipped jobs' algorithm. A four-pipe job's
# objective (configs/tune/<job>.yaml, default shc_c: 8 parameters, 4 pipes x 5 seeds)
# searched by cmaes, GN_ISRES and GN_CRS2_LM with the optimiser seeds given (default 1-3)
# at the same budget of 300 distinct points, no polish (ISRES and CRS2 with the job's
# population 40, cmaes with its own default lambda); the best 5 points of each then run
# again on validation seeds 201-205. Resumable: each run is a tune into
# results/tune/algorithms/<job>/<algorithm>_seed<k>/; scripts/algorithm_table.py
# results/tune/algorithms/<job> prints the table. About 3 min a run on the idle 2-core
# machine.
#   scripts/compare_algorithms.sh [--job shc_c] [--jobs N] [--seeds "1 2 3"] [--wormtune PATH]
# (without --wormtune it builds build/cli/wormtune and runs that)
set -euo pipefail
cd "$(dirname "$0")/.."
job=shc_c
jobs=(--jobs "$(nproc)")
seeds="1 2 3"
W=
while [ $# -gt 0 ]; do
  case "$1" in
    --job) job="$2"; shift 2 ;;
    --jobs) jobs=(--jobs "$2"); shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --wormtune) W="$2"; shift 2 ;;
    *) echo "usage: scripts/compare_algorithms.sh [--job shc_c] [--jobs N] [--seeds \"1 2 3\"] [--wormtune PATH]" >&2; exit 2 ;;
  esac
done
[ -n "$W" ] || { scripts/build.sh wormtune >/dev/null; W=build/cli/wormtune; }
for algorithm in cmaes GN_ISRES GN_CRS2_LM; do
  for seed in $seeds; do
    echo "== $job: $algorithm, seed $seed" >&2
    population=$([ "$algorithm" = cmaes ] || echo ', population: 40')
    "$W" tune "configs/tune/$job.yaml" "${jobs[@]}" --no-plots --quiet \
      --out "results/tune/algorithms/$job/${algorithm}_seed${seed}" \
      --set "algorithm={name: $algorithm, seed: $seed$population}" \
      --set stop.evaluations=300 --set polish=null --set robustness=null \
      --set 'validation={seeds: [201, 202, 203, 204, 205], top: 5}'
  done
done
