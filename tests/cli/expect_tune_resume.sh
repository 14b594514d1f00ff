#!/bin/bash
# A tuning job stopped mid-run resumes to the tune.json of an uninterrupted run, bit for
# bit: once stopped by SIGTERM (exit 130, tune.json "interrupted"), once killed with
# SIGKILL (no chance to write anything), once killed at a random moment and a random byte
# of its log changed. Usage: expect_tune_resume.sh WORMTUNE JOB WORK_DIR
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

# A kill at a random moment, then a random byte of a random row of its log changed (a
# corrupted-log mutant): the resume still ends with the uninterrupted tune.json, computing
# the mutated row's point again. The seed is printed, to replay a failure.
seed=${WORMTUNE_RESUME_SEED:-$RANDOM}
RANDOM=$seed
echo "random kill and log mutant: WORMTUNE_RESUME_SEED=$seed"
mkdir -p "$work/random"
"$wormtune" tune "$job" --out "$work/random" --jobs 1 --quiet --no-plots > "$work/random.log" 2>&1 &
pid=$!
sleep "0.$((RANDOM % 10))$((RANDOM % 10))"
kill -KILL $pid 2> /dev/null
wait $pid
logged=$(rows "$work/random")
if [ "$logged" -ge 2 ]; then
  python3 - "$work/random/evaluations.csv" $((RANDOM)) <<'PY' || fail "could not mutate the log"
import random, sys
path, seed = sys.argv[1], int(sys.argv[2])
rng = random.Random(seed)
lines = open(path, "rb").read().split(b"\n")
k = rng.choice([i for i in range(1, len(lines)) if lines[i]])
line = bytearray(lines[k])
i = rng.randrange(len(line))
line[i] = ord("9") if line[i] != ord("9") else ord("1")
lines[k] = bytes(line)
open(path, "wb").write(b"\n".join(lines))
PY
fi

for dir in term kill random; do
  "$wormtune" tune "$job" --out "$work/$dir" --jobs 2 --quiet --no-plots > /dev/null || fail "$dir: resume failed"
  cmp "$work/whole/tune.json" "$work/$dir/tune.json" || fail "$dir: the resumed tune.json differs"
  [ "$(rows "$work/$dir")" -eq "$total" ] || fail "$dir: $(rows "$work/$dir") rows, expected $total"
done
echo "resumed to the same tune.json after SIGTERM, SIGKILL and a random kill with a mutated log ($total evaluations)"
