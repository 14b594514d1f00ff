#!/bin/bash
# Under mpirun, a run past its time limit (the job's run_time_limit_s, or --run-time-limit,
# which overrides it) ends the job with rank 0's error naming the rank and the run; a worker killed mid-job ends it too (rank 0's error names the rank and the
# run it held, or, when Open MPI's mpirun tears the job down before rank 0 is heard,
# mpirun's names the rank). Either way the finished evaluations are kept, and the same
# command resumes to the tune.json of an uninterrupted one-process run, bit for bit.
#   expect_mpi_fault.sh WORMTUNE MPIEXEC JOB WORK_DIR [--set ...]
set -u
wormtune=$1 mpiexec=$2 job=$3 work=$4
shift 4
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
rows() { [ -f "$1/evaluations.csv" ] && echo $(($(wc -l < "$1/evaluations.csv") - 1)) || echo 0; }

"$wormtune" tune "$job" "$@" --out "$work/whole" --jobs 1 --quiet --no-plots > /dev/null || fail "the one-process run failed"
total=$(rows "$work/whole")

for limit in "--set run_time_limit_s=0.001" "--set run_time_limit_s=1e9 --run-time-limit 0.001"; do
  rm -rf "$work/late"
  "$mpiexec" -np 2 "$wormtune" tune "$job" "$@" --out "$work/late" --jobs 1 --quiet --no-plots $limit \
    > "$work/late.log" 2>&1 && fail "a run past its time limit ($limit) did not end the job"
  grep -q "error: rank 1 (pid [0-9]* on [^)]*) returned none of '[^']*'.* within .*a run may take 0.001 s" "$work/late.log" ||
    fail "no error naming rank 1 and its run ($limit): $(cat "$work/late.log")"
done

"$mpiexec" -np 2 "$wormtune" tune "$job" "$@" --out "$work/killed" --jobs 1 --quiet --no-plots > "$work/killed.log" 2>&1 &
mpirun_pid=$!
worker=""
for _ in $(seq 1 3000); do
  if [ "$(rows "$work/killed")" -ge 5 ]; then
    for pid in $(pgrep -P $mpirun_pid); do
      tr '\0' '\n' < /proc/$pid/environ 2> /dev/null | grep -qx OMPI_COMM_WORLD_RANK=1 && worker=$pid
    done
    break
  fi
  kill -0 $mpirun_pid 2> /dev/null || break
  sleep 0.01
done
[ -n "$worker" ] || fail "no rank 1 to kill ($(tail -5 "$work/killed.log"))"
kill -KILL "$worker"
wait $mpirun_pid && fail "the job went on after its worker was killed"
grep -Eq "error: rank 1 \(pid $worker on [^)]*\) died while simulating '|process rank 1 with PID .* signal 9" \
  "$work/killed.log" || fail "no error naming rank 1: $(cat "$work/killed.log")"
kept=$(rows "$work/killed")
[ "$kept" -ge 5 ] && [ "$kept" -lt "$total" ] || fail "$kept of $total evaluations kept"

"$mpiexec" -np 2 "$wormtune" tune "$job" "$@" --out "$work/killed" --jobs 1 --quiet --no-plots > "$work/resumed.log" 2>&1 ||
  fail "the resume failed: $(tail -5 "$work/resumed.log")"
cmp "$work/whole/tune.json" "$work/killed/tune.json" || fail "the resumed tune.json differs"
echo "the killed worker's job resumed to the same tune.json ($kept of $total evaluations kept)"
