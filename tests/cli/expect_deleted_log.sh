#!/bin/bash
# A tuning whose log is deleted while it runs stops at its next row, naming the file (exit
# 1), rather than logging rows nowhere: its evaluations.csv deleted, or its whole --out
# (which it does not create again, and whose files it does not claim in a closing message).
# Usage: expect_deleted_log.sh WORMTUNE SOURCE_DIR WORK_DIR
set -u
wormtune=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
tune=("$wormtune" tune "$src/configs/ci/tune_shc.yaml" --jobs 1 --quiet --no-plots --set stop.evaluations=100000 --out)

# deleted NAME TARGET: runs a long tuning into WORK/NAME, deletes TARGET (a path under it)
# (or, if empty, WORK/NAME itself) once the log holds two rows; returns the tuning's exit code.
deleted() {
  local out=$work/$1
  timeout 120 "${tune[@]}" "$out" > "$work/$1.log" 2>&1 &
  local pid=$!
  for _ in $(seq 1 4000); do
    [ "$(cat "$out/evaluations.csv" 2> /dev/null | wc -l)" -ge 3 ] && break
    kill -0 $pid 2> /dev/null || break
    sleep 0.005
  done
  rm -rf "$out${2:+/$2}"
  wait $pid
}

deleted log evaluations.csv; code=$?
[ $code -eq 1 ] || fail "deleted log: exit $code, expected 1 ($(cat "$work/log.log"))"
grep -q "log/evaluations.csv was deleted while the job ran" "$work/log.log" || fail "deleted log: not said: $(cat "$work/log.log")"
[ -f "$work/log/evaluations.csv" ] && fail "deleted log: evaluations.csv was written again"

deleted out ""; code=$?
[ $code -eq 1 ] || fail "deleted --out: exit $code, expected 1 ($(cat "$work/out.log"))"
grep -q "out/evaluations.csv was deleted while the job ran" "$work/out.log" || fail "deleted --out: not said: $(cat "$work/out.log")"
[ -e "$work/out" ] && fail "deleted --out: it was created again ($(ls -A "$work/out"))"
grep -q "results in" "$work/out.log" && fail "deleted --out: the closing message names files: $(cat "$work/out.log")"
echo "a tuning whose log was deleted stopped naming it"
