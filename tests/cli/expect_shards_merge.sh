#!/usr/bin/env bash
# ctest helper: two shards of a plan (--shard 1/2, 2/2) started together into one
# directory (as a Slurm job array runs them: each takes its own lock), each writing only
# its half of the runs, then the unsharded command, which reruns none of them, give the
# outputs of the whole plan run at once (same_outputs.py).
#   expect_shards_merge.sh WORMTUNE WORK_DIR PLAN
set -u
wormtune=$1 work=$2 plan=$3
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
done_runs() { find "$work/parts" -name summary.json | wc -l; }
"$wormtune" reproduce "$plan" --jobs 1 --quiet --no-plots --out "$work/whole" > /dev/null || fail "the whole plan failed"
total=$(find "$work/whole" -name summary.json | wc -l)
for i in 1 2; do
  "$wormtune" reproduce "$plan" --shard $i/2 --jobs 1 --quiet --no-plots --out "$work/parts" > "$work/shard$i.log" 2>&1 &
  pids[$i]=$!
done
for i in 1 2; do
  wait ${pids[$i]} || fail "shard $i/2, run beside the other: $(cat "$work/shard$i.log")"
  grep -q "shard $i/2: $((total / 2)) of $total runs (0 failed)" "$work/shard$i.log" || fail "shard $i/2 said: $(cat "$work/shard$i.log")"
done
[ "$(done_runs)" -eq "$total" ] || fail "the shards wrote $(done_runs) of $total runs"
"$wormtune" reproduce "$plan" --jobs 1 --no-plots --out "$work/parts" > /dev/null 2> "$work/merge.log" || fail "the merge"
skipped=$(grep -c "skip, done before" "$work/merge.log")
[ "$skipped" -eq "$total" ] || fail "the merge reran $((total - skipped)) of $total runs"
/usr/bin/python3 "$here/same_outputs.py" "$work/whole" "$work/parts" || exit 1
echo "two shards and the merge: the whole plan's outputs ($total runs)"
