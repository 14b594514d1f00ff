#!/usr/bin/env bash
# ctest helper: a sweep in two shards (--shard 1/2, 2/2) started together into one
# directory (as a Slurm job array runs them: each takes its own lock), then the unsharded
# command, which computes none of the points again, gives the whole sweep's sweep.csv and
# sweep.json (same_outputs.py).
#   expect_sweep_shards.sh WORMTUNE WORK_DIR JOB
set -u
wormtune=$1 work=$2 job=$3
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
sweep() { "$wormtune" sweep "$job" --jobs 1 --no-plots "$@"; }
sweep --quiet --out "$work/whole" > /dev/null || fail "the whole sweep failed"
total=$(($(wc -l < "$work/whole/sweep.csv") - 1))
for i in 1 2; do
  sweep --quiet --out "$work/parts" --shard $i/2 > "$work/shard$i.log" 2>&1 &
  pids[$i]=$!
done
for i in 1 2; do
  wait ${pids[$i]} || fail "shard $i/2, run beside the other: $(cat "$work/shard$i.log")"
done
[ -e "$work/parts/sweep.json" ] && fail "a shard wrote sweep.json"
rows=$(($(wc -l < "$work/parts/sweep.shard1of2.csv") - 1))
[ "$rows" -eq $(((total + 1) / 2)) ] || fail "shard 1/2 evaluated $rows of $total points"
rows=$(($(wc -l < "$work/parts/sweep.shard2of2.csv") - 1))
[ "$rows" -eq $((total / 2)) ] || fail "shard 2/2 evaluated $rows of $total points"
sweep --out "$work/parts" > /dev/null 2> "$work/merge.log" || fail "the merge: $(cat "$work/merge.log")"
from_log=$(grep -c "from the log" "$work/merge.log")
[ "$from_log" -eq "$total" ] || fail "the merge computed $((total - from_log)) of $total points again"
/usr/bin/python3 "$here/same_outputs.py" "$work/whole" "$work/parts" || exit 1
echo "two shards and the merge: the whole sweep's outputs ($total points)"
