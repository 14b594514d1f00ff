#!/bin/bash
# A job whose output is deleted while it runs stops at its next write, naming what was
# deleted (exit 1), rather than writing nowhere or into a directory made again: a tuning's
# evaluations.csv or robustness_<check>.csv deleted, or its whole --out (which it does not
# create again, and whose files it does not claim in a closing message); reproduce's --out
# deleted between its runs.
# Usage: expect_deleted_log.sh WORMTUNE SOURCE_DIR WORK_DIR
set -u
wormtune=$1 src=$2 work=$3
. "$(dirname "$0")/while_stopped.sh"
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
tune=("$wormtune" tune "$src/configs/ci/tune_shc.yaml" --jobs 1 --quiet --no-plots --out)
long=("$wormtune" tune "$src/configs/ci/tune_shc.yaml" --jobs 1 --quiet --no-plots --set stop.evaluations=100000 --out)

# deleted NAME TARGET CONDITION COMMAND...: runs COMMAND with --out WORK/NAME last; once the
# shell CONDITION holds (of $out), stops it, deletes TARGET (a path under it, or, if empty,
# WORK/NAME itself; its line count then goes to WORK/NAME.lines) and lets it go on; returns
# the command's exit code. Stopped, it makes no file while the deletion runs.
deleted() {
  local name=$1 out=$work/$1 path=$work/$1${2:+/$2} condition=$3
  shift 3
  while_stopped "$work/$name.log" "$condition" 'lines "$path" > "$work/$name.lines"; rm -rf "$path"' "$@" "$out"
}

deleted log evaluations.csv '[ $(lines "$out/evaluations.csv") -ge 3 ]' "${long[@]}"; code=$?
[ $code -eq 1 ] || fail "deleted log: exit $code, expected 1 ($(cat "$work/log.log"))"
grep -q "log/evaluations.csv was deleted while the job ran" "$work/log.log" || fail "deleted log: not said: $(cat "$work/log.log")"
[ -f "$work/log/evaluations.csv" ] && fail "deleted log: evaluations.csv was written again"

deleted out "" '[ $(lines "$out/evaluations.csv") -ge 3 ]' "${long[@]}"; code=$?
[ $code -eq 1 ] || fail "deleted --out: exit $code, expected 1 ($(cat "$work/out.log"))"
grep -q "out/evaluations.csv was deleted while the job ran" "$work/out.log" || fail "deleted --out: not said: $(cat "$work/out.log")"
[ -e "$work/out" ] && fail "deleted --out: it was created again ($(ls -A "$work/out"))"
grep -q "results in" "$work/out.log" && fail "deleted --out: the closing message names files: $(cat "$work/out.log")"

# The robustness stage's log, after its first row of two (the best's and the start's);
# should the second have come before the stop, again.
for _ in 1 2 3 4 5 6 7 8 9 10; do
  deleted robust robustness_fresh_seeds.csv '[ $(lines "$out/robustness_fresh_seeds.csv") -ge 2 ]' "${tune[@]}"; code=$?
  [ "$(cat "$work/robust.lines")" -eq 2 ] && break
done
[ "$(cat "$work/robust.lines")" -eq 2 ] || fail "deleted robustness log: never caught after its first row"
[ $code -eq 1 ] || fail "deleted robustness log: exit $code, expected 1 ($(cat "$work/robust.log"))"
grep -q "robust/robustness_fresh_seeds.csv was deleted while the job ran" "$work/robust.log" ||
  fail "deleted robustness log: not said: $(cat "$work/robust.log")"
[ -f "$work/robust/robustness_fresh_seeds.csv" ] && fail "deleted robustness log: it was written again"

# reproduce writes each run's directory under --out: deleted after two of eight runs (the rest
# leave room for a late stop on a loaded machine), it is not made again for the third.
printf 'base:\n  sim: {duration_s: 20}\nruns:\n  - {name: C, paper: C, controller: {type: shc_feedback}}\n' > "$work/plan.yaml"
deleted plan_out "" '[ $(find "$out" -name summary.json 2> /dev/null | wc -l) -ge 2 ]' \
  "$wormtune" reproduce "$work/plan.yaml" --seeds 8 --jobs 1 --no-plots --out; code=$?
[ $code -eq 1 ] || fail "deleted reproduce --out: exit $code, expected 1 ($(cat "$work/plan_out.log"))"
grep -q "the output directory .*plan_out was deleted while the job ran: not creating it again" "$work/plan_out.log" ||
  fail "deleted reproduce --out: not said: $(cat "$work/plan_out.log")"
[ -e "$work/plan_out" ] && fail "deleted reproduce --out: it was created again ($(find "$work/plan_out"))"
echo "a job whose output was deleted stopped naming it"
