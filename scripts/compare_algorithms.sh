#!/usr/bin/env bash
# Issue 19, item 7: the evidence for the shipped jobs' algorithm. configs/tune/shc_c.yaml's
# objective (8 parameters, 4 pipes x 5 seeds) searched by cmaes, GN_ISRES and GN_CRS2_LM
# with optimiser seeds 1-3 at the same budget of 300 distinct points, no polish (ISRES and
# CRS2 with the job's population 40, cmaes with its own default lambda); the best
# 5 points of each then run again on validation seeds 201-205. Resumable (each run is a
# tune into results/tune/algorithms/<algorithm>_seed<k>/); the table is
# scripts/algorithm_table.py's. About 25 min on the idle 2-core machine.
#   scripts/compare_algorithms.sh [--jobs N] [--seeds "1 2 3"]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=(--jobs "$(nproc)")
seeds="1 2 3"
while [ $# -gt 0 ]; do
  case "$1" in
    --jobs) jobs=(--jobs "$2"); shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    *) echo "usage: scripts/compare_algorithms.sh [--jobs N] [--seeds \"1 2 3\"]" >&2; exit 2 ;;
  esac
done
scripts/build.sh wormtune >/dev/null
for algorithm in cmaes GN_ISRES GN_CRS2_LM; do
  for seed in $seeds; do
    echo "== $algorithm, seed $seed" >&2
    build/cli/wormtune tune configs/tune/shc_c.yaml "${jobs[@]}" --no-plots --quiet \
      --out "results/tune/algorithms/${algorithm}_seed${seed}" \
      --set "algorithm={name: $algorithm, seed: $seed$([ "$algorithm" = cmaes ] || echo ', population: 40')}" \
      --set stop.evaluations=300 --set polish=null --set robustness=null \
      --set 'validation={seeds: [201, 202, 203, 204, 205], top: 5}'
  done
done
