#!/bin/bash
# Under mpirun, a plan's and a gait job's run_time_limit_s end the job as tune's does, with
# rank 0's error naming the rank and the run; --run-time-limit overrides the key, and no
# output holds it. Rank 0's own threads keep the limit too, and take runs only once every
# other rank has its first batch, so gait's runs (one at a time) leave rank 0.
#   expect_mpi_job_limits.sh WORMTUNE MPIEXEC SOURCE_DIR WORK_DIR
set -u
wormtune=$1 mpiexec=$2 src=$3 work=$4
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
late="error: rank 1 (pid [0-9]* on [^)]*) did not finish"
limit="(a run may take 0.001 s: --run-time-limit, or the job's run_time_limit_s)"

# A plan's key (0.001 s, which no run keeps to) under --run-time-limit, which overrides it.
printf 'base:\n  sim: {duration_s: 0.2}\nrun_time_limit_s: 0.001\nruns:\n  - {name: C, controller: {type: shc_feedback}, pipes: [straight]}\n' \
  > "$work/plan.yaml"
"$mpiexec" -np 2 "$wormtune" --run-time-limit 1e9 reproduce "$work/plan.yaml" --out "$work/plan" --no-plots \
  > "$work/plan.log" 2>&1 || fail "--run-time-limit did not override the plan's key: $(tail -5 "$work/plan.log")"

# A gait job's key: its first run, controller A's cycle, goes to rank 1 (not rank 0's thread).
cp "$src/configs/ci/gait_small.yaml" "$work/gait.yaml" && echo "run_time_limit_s: 0.001" >> "$work/gait.yaml"
small="--set starts.perturbed=0 --set replay.periods=1 --quiet --no-plots"
"$mpiexec" -np 2 "$wormtune" gait "$work/gait.yaml" $small --out "$work/gait" > "$work/gait.log" 2>&1 &&
  fail "a gait job's run past its run_time_limit_s did not end the job"
grep -q "$late 'gait controller A start' $limit" "$work/gait.log" ||
  fail "no error naming rank 1 and the gait's run: $(cat "$work/gait.log")"
"$mpiexec" -np 2 "$wormtune" gait "$work/gait.yaml" $small --out "$work/gait" --run-time-limit 1e9 \
  > "$work/gait.log" 2>&1 || fail "--run-time-limit did not override the gait job's key: $(tail -5 "$work/gait.log")"
found=$(grep -rl run_time_limit "$work/plan" "$work/gait")
[ -z "$found" ] || fail "outputs hold the key: $found"

# A run on rank 0's own thread, and a plan's key: rank 1 takes the first (short) run, rank 0
# the long one, which it abandons after the plan's 1 s rather than simulate 1000 s.
printf 'base:\n  sim: {duration_s: 1000}\n  output: {every_s: 1}\nrun_time_limit_s: 1\nruns:\n%s\n%s\n' \
  "  - {name: short, pipes: [{name: short, preset: straight, length_m: 0.49}]}" \
  "  - {name: long, pipes: [{name: long, preset: straight, length_m: 10000}]}" > "$work/local.yaml"
"$mpiexec" -np 2 "$wormtune" reproduce "$work/local.yaml" --out "$work/local" --jobs 1 --no-plots \
  > "$work/local.log" 2>&1 && fail "a run past its limit on rank 0's thread did not end the job"
grep -q "error: rank 0 (pid [0-9]* on [^)]*) did not finish 'long long' on its own thread (a run may take 1 s" \
  "$work/local.log" || fail "no error naming rank 0 and its run: $(cat "$work/local.log")"
[ -f "$work/local/short_short/summary.json" ] && [ ! -f "$work/local/long_long/summary.json" ] ||
  fail "the finished run is not kept, or the abandoned one wrote its summary"
# A worker keeps the limit per run, as rank 0's threads do, not per batch: rank 1's first
# batch is 'long' and a short run (2 rounds: 2 s), and it abandons 'long' after 1 s.
printf 'base:\n  sim: {duration_s: 1000}\n  output: {every_s: 1}\nrun_time_limit_s: 1\nruns:\n%s\n%s\n' \
  "  - {name: long, pipes: [{name: long, preset: straight, length_m: 10000}]}" \
  "  - {name: short, pipes: [$(for k in 1 2 3 4 5 6 7; do printf '{name: s%d, preset: straight, length_m: 0.49}, ' $k; done)]}" \
  > "$work/worker.yaml"
"$mpiexec" -np 2 "$wormtune" reproduce "$work/worker.yaml" --out "$work/worker" --jobs 1 --no-plots \
  > "$work/worker.log" 2>&1 && fail "a run past its limit on rank 1 did not end the job"
grep -q "error: rank 1 (pid [0-9]* on [^)]*) did not finish 'long long' (a run may take 1 s" "$work/worker.log" ||
  fail "no error naming rank 1 and its run: $(cat "$work/worker.log")"

echo "plan and gait run time limits: honoured, overridden, in no output; rank 0's own thread limited; a worker's run limited"
