#!/usr/bin/env bash
# ctest helper: two shards of a plan (--shard 1/2, 2/2) into one directory, each writing
# only its half of the runs, then the unsharded command, which reruns none of them, give
# the outputs of the whole plan run at once (same_outputs.py).
#   expect_shards_merge.sh WORMTUNE WORK_DIR PLAN
set -u
wormtune=$1 work=$2 plan=$3
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
done_runs() { find "$work/parts" -name summary.json | wc -l; }
"$wormtune" reproduce "$plan" --jobs 1 --quiet --no-plots --out "$work/whole" > /dev/null || fail "the whole plan failed"
total=$(find "$work/whole" -name summary.json | wc -l)
"$wormtune" reproduce "$plan" --shard 1/2 --jobs 1 --quiet --no-plots --out "$work/parts" > "$work/shard1.log" ||
  fail "shard 1/2: $(cat "$work/shard1.log")"
half=$(done_runs)
[ "$half" -eq $((total / 2)) ] || fail "shard 1/2 wrote $half of $total runs"
grep -q "shard 1/2: $half of $total runs (0 failed)" "$work/shard1.log" || fail "shard 1/2 said: $(cat "$work/shard1.log")"
"$wormtune" reproduce "$plan" --shard 2/2 --jobs 1 --quiet --no-plots --out "$work/parts" > /dev/null || fail "shard 2/2"
[ "$(done_runs)" -eq "$total" ] || fail "the shards wrote $(done_runs) of $total runs"
"$wormtune" reproduce "$plan" --jobs 1 --no-plots --out "$work/parts" > /dev/null 2> "$work/merge.log" || fail "the merge"
skipped=$(grep -c "skip, done before" "$work/merge.log")
[ "$skipped" -eq "$total" ] || fail "the merge reran $((total - skipped)) of $total runs"
/usr/bin/python3 "$here/same_outputs.py" "$work/whole" "$work/parts" || exit 1
echo "two shards and the merge: the whole plan's outputs ($total runs)"
