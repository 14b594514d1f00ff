#!/usr/bin/env bash
# ctest helper: scripts/slurm/tune_seeds.sbatch run as a Slurm array task runs (in its submit
# directory, SLURM_ARRAY_TASK_ID the seed, wormtune on the PATH) tunes with that
# algorithm.seed into runs/tune/NAME_seedK under the submit directory, not into the clone's
# results/, or into OUT/NAME_seedK given one, and `wormtune compare OUT/*` compares them; a
# task without an array id stops with exit 2.
#   expect_slurm_tune_seeds.sh WORMTUNE SOURCE_DIR WORK_DIR
set -u
wormtune=$1 source=$2 work=$3
script=$source/scripts/slurm/tune_seeds.sbatch job=$source/configs/ci/tune_sine.yaml
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
export PATH=$(dirname "$wormtune"):$PATH SLURM_CPUS_PER_TASK=1 SLURM_SUBMIT_DIR=$work
small=(--set stop.evaluations=2 --set robustness.finer_step=false --quiet --no-plots)
(unset SLURM_ARRAY_TASK_ID; "$script" "$job") > bad.log 2>&1
code=$?
[ $code -eq 2 ] && grep -q -- "--array=1-10 (SLURM_ARRAY_TASK_ID is 'unset')" bad.log ||
  fail "no array task id: exit $code (want 2 and --array=1-10): $(cat bad.log)"
[ -e runs ] && fail "a task without an array id wrote runs/"
SLURM_ARRAY_TASK_ID=3 "$script" "$job" "" "${small[@]}" > task3.log 2>&1 || fail "array task 3: $(cat task3.log)"
grep -q '"algorithm_seed": 3,' runs/tune/tune_sine_seed3/job.json || fail "no runs/tune/tune_sine_seed3 of seed 3"
[ -e "$source/results/tune/tune_sine_seed3" ] && fail "array task 3 wrote into the clone's results/"
SLURM_ARRAY_TASK_ID=4 "$script" "$job" "$work/mine" "${small[@]}" > task4.log 2>&1 || fail "array task 4: $(cat task4.log)"
grep -q '"algorithm_seed": 4,' mine/tune_sine_seed4/job.json || fail "no OUT/tune_sine_seed4 of seed 4"
# The comparison the script's comment gives (compare OUT/*: OUT holds one directory a seed).
SLURM_ARRAY_TASK_ID=5 "$script" "$job" "" "${small[@]}" > task5.log 2>&1 || fail "array task 5: $(cat task5.log)"
"$wormtune" compare runs/tune/* --out compared --no-plots > compare.log 2>&1 || fail "compare OUT/*: $(cat compare.log)"
grep -q "tune_sine_seed3" compared/* && grep -q "tune_sine_seed5" compared/* || fail "compare OUT/* lacks a seed: $(ls compared)"
echo "the Slurm array's seed tasks: runs/tune/NAME_seedK, or OUT/NAME_seedK"
