#!/bin/bash
# A job whose --out is moved (mv) while it runs stops at its next write, naming where it
# went (exit 1), rather than making the old path again without a lock and splitting its
# results between the two: a tuning moved after three evaluations, and reproduce moved
# between its runs; a tuning resumed where it was moved to finishes there.
# Usage: expect_moved_out.sh WORMTUNE SOURCE_DIR WORK_DIR
set -u
wormtune=$1 src=$2 work=$3
. "$(dirname "$0")/while_stopped.sh"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
long=("$wormtune" tune "$src/configs/ci/tune_shc.yaml" --jobs 1 --quiet --no-plots --set stop.evaluations=100000 --out)

# moved NAME CONDITION COMMAND...: runs COMMAND with --out WORK/NAME last; once the shell
# CONDITION holds (of $out), stops it, moves WORK/NAME to WORK/NAME.moved (its line count of
# evaluations.csv then goes to WORK/NAME.lines) and lets it go on; returns its exit code.
moved() {
  local name=$1 out=$work/$1 condition=$2
  shift 2
  while_stopped "$work/$name.log" "$condition" 'lines "$out/evaluations.csv" > "$work/$name.lines"; mv "$out" "$out.moved"' \
    "$@" "$out"
}

moved tune '[ $(lines "$out/evaluations.csv") -ge 3 ]' "${long[@]}"; code=$?
[ $code -eq 1 ] || fail "moved --out: exit $code, expected 1 ($(cat "$work/tune.log"))"
grep -q "the output directory .*/tune was moved to .*/tune.moved while the job ran: not writing evaluations.csv" "$work/tune.log" ||
  fail "moved --out: not said: $(cat "$work/tune.log")"
[ -e "$work/tune" ] && fail "moved --out: its old path was made again ($(ls -A "$work/tune"))"
grep -q "results in" "$work/tune.log" && fail "moved --out: the closing message names files: $(cat "$work/tune.log")"
[ "$(lines "$work/tune.moved/evaluations.csv")" -ge "$(cat "$work/tune.lines")" ] ||
  fail "moved --out: rows lost from evaluations.csv ($(cat "$work/tune.lines") before the move)"
# Resumed where it now is, it goes on there and keeps the rows made before the move.
"$wormtune" tune "$src/configs/ci/tune_shc.yaml" --jobs 1 --quiet --no-plots --out "$work/tune.moved" \
  > "$work/resume.log" 2>&1 || fail "resumed where it was moved to: exit $? ($(cat "$work/resume.log"))"
[ -f "$work/tune.moved/tune.json" ] || fail "resumed where it was moved to: no tune.json"
reused=$(grep -o '"from_log": [0-9]*' "$work/tune.moved/timing.json" | grep -o '[0-9]*$')
[ "${reused:-0}" -ge 2 ] || fail "resumed where it was moved to: the rows logged before the move not reused ($(cat "$work/tune.moved/timing.json"))"

# reproduce's --out moved after two of eight runs: the third is not written under the old name.
printf 'base:\n  sim: {duration_s: 20}\nruns:\n  - {name: C, paper: C, controller: {type: shc_feedback}}\n' > "$work/plan.yaml"
moved plan '[ $(find "$out" -name summary.json 2> /dev/null | wc -l) -ge 2 ]' \
  "$wormtune" reproduce "$work/plan.yaml" --seeds 8 --jobs 1 --no-plots --out; code=$?
[ $code -eq 1 ] || fail "moved reproduce --out: exit $code, expected 1 ($(cat "$work/plan.log"))"
grep -q "the output directory .*/plan was moved to .*/plan.moved while the job ran" "$work/plan.log" ||
  fail "moved reproduce --out: not said: $(cat "$work/plan.log")"
[ -e "$work/plan" ] && fail "moved reproduce --out: its old path was made again ($(find "$work/plan"))"
echo "a job whose output was moved stopped naming where it went"
