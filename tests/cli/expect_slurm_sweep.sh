#!/usr/bin/env bash
# ctest helper: scripts/slurm/sweep_shards.sbatch run as Slurm runs a job array (both
# tasks at once, SLURM_ARRAY_TASK_ID 1 and 2, wormtune on the PATH), then the merge its
# header gives (the --wrap command, JOB and OUT filled in), gives the whole sweep's
# sweep.csv and sweep.json (same_outputs.py) without computing a point again.
#   expect_slurm_sweep.sh WORMTUNE SOURCE_DIR WORK_DIR JOB WHOLE_DIR
set -u
wormtune=$1 source=$2 work=$3 job=$4 whole=$5
here=$(dirname "$0")
script=$source/scripts/slurm/sweep_shards.sbatch
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
export PATH=$(dirname "$wormtune"):$PATH SLURM_CPUS_PER_TASK=1
for i in 1 2; do
  SLURM_ARRAY_TASK_ID=$i "$script" "$job" "$work/out" 2 > "$work/task$i.log" 2>&1 &
  pids[$i]=$!
done
for i in 1 2; do
  wait ${pids[$i]} || fail "array task $i: $(cat "$work/task$i.log")"
  [ -f "$work/out/sweep.shard${i}of2.csv" ] || fail "array task $i wrote no sweep.shard${i}of2.csv"
done
[ -e "$work/out/sweep.json" ] && fail "an array task wrote sweep.json"
merge=$(sed -n 's/^#.*--wrap "\(.*\)"$/\1/p' "$script")
[ -n "$merge" ] || fail "no merge command (--wrap \"...\") in the script's header"
read -r -a command <<< "${merge//JOB/$job}"
command=("${command[@]//OUT/$work/out}")
"${command[@]}" --no-plots > /dev/null 2> "$work/merge.log" || fail "the merge ${command[*]}: $(cat "$work/merge.log")"
total=$(($(wc -l < "$whole/sweep.csv") - 1))
from_log=$(grep -c "from the log" "$work/merge.log")
[ "$from_log" -eq "$total" ] || fail "the merge computed $((total - from_log)) of $total points again"
/usr/bin/python3 "$here/same_outputs.py" "$whole" "$work/out" || exit 1
echo "the Slurm array's two shards and its merge: the whole sweep's outputs ($total points)"
