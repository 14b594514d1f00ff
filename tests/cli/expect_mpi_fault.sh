#!/bin/bash
# Under mpirun, a run past its time limit (the job's run_time_limit_s, or --run-time-limit,
# which overrides it) ends the job with rank 0's error naming a rank and the run; a worker
# killed mid-job ends it too, with rank 0's error naming the rank and the run it held (Open
# MPI's mpirun runs with --enable-recovery, or it tears the job down as soon as a rank dies,
# before rank 0 is heard; then it may exit 0 after rank 0's MPI_Abort, so the message is
# what counts). The finished evaluations are kept, and the same command resumes to the
# tune.json of an uninterrupted one-process run, bit for bit. A worker frozen between two
# batches (it stops itself: WORMTUNE_TEST_WORKER_FAULT) ends the job with rank 0's error too,
# at the time limit, rather than leave rank 0 blocked in its send. A message rank 0 cannot
# read ends a plan at once with rank 0's error naming the rank and the runs it holds, not
# once rank 0's own thread has gone through the rest of the list; the plan then resumes.
#   expect_mpi_fault.sh WORMTUNE MPIEXEC JOB WORK_DIR [--set ...]
set -u
wormtune=$1 mpiexec=$2 job=$3 work=$4
shift 4
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
# A tuning's runs are named by the point they belong to (their titles repeat at every point).
point="(at controller.shc.gamma=[-0-9.e+]*, controller.anchor.G_max_N=[-0-9.e+]*, controller.feedback.kappa=[-0-9.e+]*)"
rows() { [ -f "$1/evaluations.csv" ] && echo $(($(wc -l < "$1/evaluations.csv") - 1)) || echo 0; }

"$wormtune" tune "$job" "$@" --out "$work/whole" --jobs 1 --quiet --no-plots > /dev/null || fail "the one-process run failed"
total=$(rows "$work/whole")

for limit in "--set run_time_limit_s=0.001" "--set run_time_limit_s=1e9 --run-time-limit 0.001"; do
  rm -rf "$work/late"
  "$mpiexec" -np 2 "$wormtune" tune "$job" "$@" --out "$work/late" --jobs 1 --quiet --no-plots $limit \
    > "$work/late.log" 2>&1 && fail "a run past its time limit ($limit) did not end the job"
  grep -q "error: rank [01] (pid [0-9]* on [^)]*) did not finish 'base seed [0-9]*' $point.*(a run may take 0.001 s" "$work/late.log" ||
    fail "no error naming a rank and its run ($limit): $(cat "$work/late.log")"
done

recovery=""
"$mpiexec" --version 2>&1 | grep -q "Open MPI" && recovery=--enable-recovery
# signal_worker SIGNAL NAME [option...]: runs the job into $work/NAME, sends SIGNAL to rank 1
# once 5 evaluations are written, and waits for the job's end; sets $worker.
signal_worker() {
  local signal=$1 name=$2
  shift 2
  "$mpiexec" $recovery -np 2 "$wormtune" tune "$job" "${args[@]}" --out "$work/$name" --quiet --no-plots "$@" \
    > "$work/$name.log" 2>&1 &
  local mpirun_pid=$!
  worker=""
  for _ in $(seq 1 3000); do
    if [ "$(rows "$work/$name")" -ge 5 ]; then
      for pid in $(pgrep -P $mpirun_pid); do
        tr '\0' '\n' < /proc/$pid/environ 2> /dev/null | grep -qx OMPI_COMM_WORLD_RANK=1 && worker=$pid
      done
      break
    fi
    kill -0 $mpirun_pid 2> /dev/null || break
    sleep 0.01
  done
  [ -n "$worker" ] || fail "no rank 1 to signal ($(tail -5 "$work/$name.log"))"
  kill -$signal "$worker"
  wait $mpirun_pid
  # One error: a fault ends the job at once, though the solver goes on after an error.
  [ "$(grep -c "^error: " "$work/$name.log")" -eq 1 ] || fail "not one error line: $(cat "$work/$name.log")"
}
args=("$@")

# A worker frozen once it has answered 3 batches: rank 0's 4th batch is never taken (a
# blocking send would wait for ever), and rank 0 names the rank at the limit. (A freeze
# mid-batch, which a SIGSTOP from outside almost always hits, ends the same way.)
WORMTUNE_TEST_WORKER_FAULT=freeze:3 timeout 60 "$mpiexec" $recovery -np 2 "$wormtune" tune "$job" "$@" \
  --out "$work/frozen_between" --jobs 1 --quiet --no-plots --run-time-limit 2 > "$work/frozen_between.log" 2>&1
grep -q "^error: rank 1 (pid [0-9]* on [^)]*) returned none of 'base seed [0-9]*' $point within [0-9]* s (a run may take 2 s" \
  "$work/frozen_between.log" || fail "no error of rank 0's naming rank 1, frozen between batches: $(cat "$work/frozen_between.log")"
[ "$(rows "$work/frozen_between")" -eq 3 ] || fail "not the 3 evaluations before the freeze kept"
[ "$(grep -c "^error: " "$work/frozen_between.log")" -eq 1 ] || fail "not one error line: $(cat "$work/frozen_between.log")"

signal_worker KILL killed --jobs 1
grep -q "error: rank 1 (pid $worker on [^)]*) died while simulating 'base seed [0-9]*' $point" "$work/killed.log" ||
  fail "no error of rank 0's naming rank 1: $(cat "$work/killed.log")"
kept=$(rows "$work/killed")
[ "$kept" -ge 5 ] && [ "$kept" -lt "$total" ] || fail "$kept of $total evaluations kept"

"$mpiexec" -np 2 "$wormtune" tune "$job" "$@" --out "$work/killed" --jobs 1 --quiet --no-plots > "$work/resumed.log" 2>&1 ||
  fail "the resume failed: $(tail -5 "$work/resumed.log")"
cmp "$work/whole/tune.json" "$work/killed/tune.json" || fail "the resumed tune.json differs"

# A reply cut short, at once, to rank 1's first batch of a plan's 12 runs (rank 1 takes 3,
# rank 0's thread the others, one at a time, so without the fault's stop it would write 9).
printf 'base:\n  body: {segments: 12}\n  sim: {duration_s: 3}\n  output: {every_s: 0.5}\nseeds: [%s]\nruns:\n%s\n' \
  "$(seq -s ', ' 1 12)" \
  "  - {name: C, controller: {type: shc_feedback}, pipes: [{name: long, preset: straight, length_m: 5}]}" > "$work/plan.yaml"
"$wormtune" reproduce "$work/plan.yaml" --out "$work/plan_whole" --jobs 2 --no-plots > /dev/null 2>&1 || fail "the plan failed"
WORMTUNE_TEST_WORKER_FAULT=garble:0 "$mpiexec" $recovery -np 2 "$wormtune" reproduce "$work/plan.yaml" \
  --out "$work/plan" --jobs 1 --no-plots > "$work/plan.log" 2>&1
grep -q "^error: MPI receive from rank 1: a message that is not whole (.*); rank 1 (pid [0-9]* on [^)]*) held 'C seed 1 long', 'C seed 2 long', 'C seed 3 long'; every finished result is kept" \
  "$work/plan.log" || fail "no error of rank 0's naming the message, rank 1 and its runs: $(cat "$work/plan.log")"
[ "$(grep -c "^error: " "$work/plan.log")" -eq 1 ] || fail "not one error line: $(cat "$work/plan.log")"
written=$(ls "$work"/plan/*/summary.json 2> /dev/null | wc -l)
[ "$written" -lt 9 ] || fail "rank 0's thread went on through the list after the fault ($written runs written)"
"$mpiexec" -np 2 "$wormtune" reproduce "$work/plan.yaml" --out "$work/plan" --jobs 1 --no-plots > "$work/plan.log" 2>&1 ||
  fail "the plan's resume failed: $(tail -5 "$work/plan.log")"
for run in "$work"/plan_whole/*/; do
  cmp "$run/summary.json" "$work/plan/$(basename "$run")/summary.json" || fail "the resumed plan's $(basename "$run") differs"
done
rm -rf "$work/plan" "$work/plan_whole"  # 2 x 12 runs' files
echo "the killed worker's job resumed to the same tune.json ($kept of $total evaluations kept);" \
  "a frozen rank and a cut message were named; the plan resumed ($written of 12 runs kept)"
