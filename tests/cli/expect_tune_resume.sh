#!/bin/bash
# A tuning job stopped mid-run resumes to the tune.json of an uninterrupted run, bit for
# bit: once stopped by SIGTERM (exit 130, tune.json "interrupted"), once killed with
# SIGKILL (no chance to write anything). Usage: expect_tune_resume.sh WORMTUNE JOB WORK_DIR
set -u
wormtune=$1 job=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
rows() { [ -f "$1/evaluations.csv" ] && echo $(($(wc -l < "$1/evaluations.csv") - 1)) || echo 0; }

"$wormtune" tune "$job" --out "$work/whole" --jobs 1 --quiet --no-plots > /dev/null || fail "the uninterrupted run failed"
total=$(rows "$work/whole")

# Starts the job into $1 and sends signal $2 once 5 evaluations are logged; returns its exit code.
interrupt() {
  "$wormtune" tune "$job" --out "$1" --jobs 1 --quiet --no-plots > "$1.log" 2>&1 &
  local pid=$!
  for _ in $(seq 1 2000); do
    [ "$(rows "$1")" -ge 5 ] && break
    kill -0 $pid 2> /dev/null || break
    sleep 0.01
  done
  kill -"$2" $pid 2> /dev/null
  wait $pid
}

mkdir -p "$work/term" "$work/kill"
interrupt "$work/term" TERM; code=$?
[ $code -eq 130 ] || fail "SIGTERM: exit $code, expected 130 ($(cat "$work/term.log"))"
grep -q '"status": "interrupted"' "$work/term/tune.json" || fail "SIGTERM: tune.json does not say interrupted"
[ "$(rows "$work/term")" -lt "$total" ] || fail "SIGTERM came after the end: nothing was resumed"

interrupt "$work/kill" KILL; code=$?
[ $code -eq 137 ] || fail "SIGKILL: exit $code, expected 137 (killed): the job ended before the kill"
[ "$(rows "$work/kill")" -lt "$total" ] || fail "SIGKILL came after the end"

for dir in term kill; do
  "$wormtune" tune "$job" --out "$work/$dir" --jobs 2 --quiet --no-plots > /dev/null || fail "$dir: resume failed"
  cmp "$work/whole/tune.json" "$work/$dir/tune.json" || fail "$dir: the resumed tune.json differs"
  [ "$(rows "$work/$dir")" -eq "$total" ] || fail "$dir: $(rows "$work/$dir") rows, expected $total"
done
echo "resumed to the same tune.json after SIGTERM and SIGKILL ($total evaluations)"
