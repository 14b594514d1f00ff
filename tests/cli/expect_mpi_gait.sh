#!/bin/bash
# Under mpirun, every rank reads controller D's gait file from its own file system: a rank
# whose copy holds another gait ends the job with an error naming the rank, the run and
# the file (its checksum against rank 0's) instead of simulating another gait; a rank
# that has no copy ends it naming the rank, the run and the missing file; the rerun with
# the same files on every rank resumes to the one-process outputs. The two ranks read
# different files under one path, /proc/self/cwd/gait.csv, from different working
# directories (mpirun's -wdir per rank).
#   expect_mpi_gait.sh WORMTUNE MPIEXEC SOURCE_DIR WORK_DIR
set -u
wormtune=$1 mpiexec=$2 source=$3 work=$4
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work/a" "$work/b" "$work/a2" "$work/none"
fail() { echo "FAIL: $*"; exit 1; }
cp "$source/results/gait/paper_free/gait.csv" "$work/a/"
cp "$source/results/gait/paper_free/gait.csv" "$work/a2/"
cp "$source/results/gait/paper_free_margins/gait.csv" "$work/b/"
cat > "$work/plan.yaml" << 'PLAN'
base:
  sim: {duration_s: 1.5}
seeds: [1, 2, 3, 4]
start_offset_m: 1.0e-7
runs:
  - name: D
    controller: {type: gait_follower, gait_follower: {file: /proc/self/cwd/gait.csv}}
    pipes: [{name: short, preset: straight, length_m: 0.6}]
PLAN
plan=("$wormtune" reproduce "$work/plan.yaml" --jobs 1 --quiet --no-plots)
(cd "$work/a" && "${plan[@]}" --out "$work/one" > "$work/one.log" 2>&1) || fail "one process: $(cat "$work/one.log")"
# ranks DIR0 DIR1 OUT: the plan on two ranks into OUT, rank 0 in DIR0, rank 1 in DIR1 (a
# fresh OUT: where rank 0 finds runs done, its own thread may take every other run).
ranks() { "$mpiexec" -np 1 -wdir "$1" "${plan[@]}" --out "$3" : -np 1 -wdir "$2" "${plan[@]}" --out "$3"; }
ranks "$work/a" "$work/b" "$work/two" > "$work/other.log" 2>&1 && fail "a rank with another gait simulated it"
grep -q "error: rank 1 (pid [0-9]* on [^)]*) could not simulate 'D seed [0-9] short': .*gait_follower.file /proc/self/cwd/gait.csv holds another gait" \
  "$work/other.log" || fail "no error naming rank 1, its run and the gait file: $(cat "$work/other.log")"
ranks "$work/a" "$work/none" "$work/missing" > "$work/missing.log" 2>&1 && fail "a rank without the gait file simulated"
grep -q "error: rank 1 (pid [0-9]* on [^)]*) could not simulate 'D seed [0-9] short': .*controller.gait_follower.file: cannot read '/proc/self/cwd/gait.csv': no such file" \
  "$work/missing.log" || fail "no error naming rank 1, its run and the missing gait file: $(cat "$work/missing.log")"
ranks "$work/a" "$work/a2" "$work/two" > "$work/same.log" 2>&1 || fail "the same gait on both ranks: $(tail -5 "$work/same.log")"
/usr/bin/python3 "$here/same_outputs.py" "$work/one" "$work/two" > /dev/null || fail "the outputs differ from one process's"
echo "a rank with another gait file was refused, a rank without one too, and the same files gave the one process's outputs"
