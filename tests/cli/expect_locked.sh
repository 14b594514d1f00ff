#!/bin/bash
# Two jobs never write into one output directory: while a tuning runs into DIR, every job
# kind asked to write there exits 2 naming the holder's pid; once the holder is gone (even
# killed with SIGKILL, which leaves its lock file behind), DIR is free again.
# Usage: expect_locked.sh WORMTUNE SOURCE_DIR WORK_DIR
set -u
wormtune=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
out=$work/out
job=$src/configs/ci/tune_shc.yaml

"$wormtune" tune "$job" --out "$out" --jobs 1 --quiet --no-plots --set stop.evaluations=100000 > "$work/holder.log" 2>&1 &  # outlives the checks
holder=$!
for _ in $(seq 1 1000); do
  grep -q "pid $holder" "$out/.wormtune.lock" 2> /dev/null && break
  sleep 0.01
done
grep -q "pid $holder" "$out/.wormtune.lock" 2> /dev/null || fail "the tuning wrote no lock file naming pid $holder"

refused() {  # refused NAME ARGS...: the command exits 2 naming the holder
  "$wormtune" "${@:2}" > "$work/$1.log" 2>&1
  local code=$?
  [ $code -eq 2 ] || fail "$1: exit $code, expected 2 ($(cat "$work/$1.log"))"
  grep -q "in use by wormtune tune (pid $holder)" "$work/$1.log" || fail "$1 does not name the holder: $(cat "$work/$1.log")"
}
refused tune tune "$job" --out "$out" --jobs 1 --quiet --no-plots --set stop.evaluations=100000
refused simulate simulate "$src/configs/paper_sine_straight.yaml" --quiet --out "$out"
refused reproduce reproduce "$src/configs/paper_reproduce.yaml" --seeds 1 --quiet --no-plots --out "$out"
refused fit_sine fit-sine "$src/configs/paper_sine_straight.yaml" --quiet --no-plots --out "$out"
refused gait gait "$src/configs/ci/gait_small.yaml" --quiet --no-plots --out "$out"
refused sweep sweep "$src/configs/ci/sweep_small.yaml" --quiet --no-plots --out "$out"
refused compare compare "$src/results/reproduce" --no-plots --out "$out"
kill -0 $holder 2> /dev/null || fail "the tuning ended before the others were refused"

kill -KILL $holder
wait $holder 2> /dev/null
"$wormtune" tune "$job" --out "$out" --jobs 1 --quiet --no-plots --set stop.evaluations=2 > "$work/after.log" 2>&1
code=$?
[ $code -eq 0 ] || [ $code -eq 3 ] || fail "after the holder died: exit $code ($(cat "$work/after.log"))"
echo "every job kind refused the locked directory; free again after a kill"
