#!/bin/bash
# Under mpirun, a signal ends the job as it ends a threaded one: every rank abandons its
# running runs, rank 0 keeps every finished result, says "interrupted: ... run the same
# command again to resume", ends the session cleanly (no MPI_Abort, no "error:") and
# exits 130; the same command (under mpirun, or, for the sweep and the plan, without it)
# then resumes to the one-process run's result, bit for bit.
#   tune:      SIGINT to mpirun, which passes it on to every rank as SIGTERM a second later (mpirun
#              itself then exits 1, whatever its ranks return: Open MPI's rule);
#   sweep:     SIGTERM to every rank at once, as Slurm's scancel and time limit send it;
#   reproduce: SIGTERM to rank 0 alone, which tells rank 1 to abandon its batch; then
#              SIGTERM to rank 1 alone, which abandons its batch and says so with it.
#   expect_mpi_interrupts.sh WORMTUNE MPIEXEC SOURCE_DIR WORK_DIR
set -u
wormtune=$1 mpiexec=$2 source=$3 work=$4
here=$(dirname "$0")
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
rows() { [ -f "$1" ] && echo $(($(wc -l < "$1") - 1)) || echo 0; }
summaries() { find "$1" -name summary.json 2> /dev/null | wc -l; }
# The pid of rank R among mpirun M's children.
rank_pid() {
  for pid in $(pgrep -P "$1"); do
    tr '\0' '\n' < /proc/$pid/environ 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2" && echo "$pid"
  done
}
# interrupt NAME CONDITION TARGET SIGNAL COMMAND...: runs COMMAND under mpirun -np 2 into
# $work/NAME, logging to $work/NAME.log, and once the shell CONDITION holds sends SIGNAL to
# TARGET (mpirun, rank0, rank1 or ranks); returns mpirun's exit code.
interrupt() {
  local name=$1 condition=$2 target=$3 signal=$4
  shift 4
  "$mpiexec" -np 2 "$@" --out "$work/$name" > "$work/$name.log" 2>&1 &
  local mpirun=$!
  for _ in $(seq 1 3000); do
    eval "$condition" && break
    kill -0 $mpirun 2> /dev/null || break
    sleep 0.01
  done
  case $target in
    mpirun) kill -"$signal" $mpirun ;;
    rank0) kill -"$signal" $(rank_pid $mpirun 0) ;;
    rank1) kill -"$signal" $(rank_pid $mpirun 1) ;;
    ranks) kill -"$signal" $(rank_pid $mpirun 0) $(rank_pid $mpirun 1) ;;
  esac
  wait $mpirun
}
# check NAME EXPECTED_EXIT CODE: the exit code, the message, and no fault.
check() {
  [ "$3" -eq "$2" ] || fail "$1: mpirun exited $3, expected $2 ($(tail -5 "$work/$1.log"))"
  grep -q "interrupted: .*run the same command again to resume" "$work/$1.log" || fail "$1: no message: $(cat "$work/$1.log")"
  grep -q "error:\|MPI_ABORT" "$work/$1.log" && fail "$1 ended as a fault: $(cat "$work/$1.log")"
  return 0
}

# A budget the job cannot reach before mpirun's SIGTERM comes (a second after the SIGINT);
# the resume then asks for a few evaluations more than were kept (a budget may change on
# resume) and ends as a one-process run of that budget does.
tune=("$wormtune" tune "$source/configs/ci/tune_shc.yaml" --set base.sim.duration_s=2 --jobs 1 --quiet --no-plots)
interrupt t_cut '[ $(rows "$work/t_cut/evaluations.csv") -ge 3 ]' mpirun INT "${tune[@]}" --set stop.evaluations=5000
check t_cut 1 $?
kept=$(rows "$work/t_cut/evaluations.csv")
[ "$kept" -ge 3 ] && [ "$kept" -lt 5000 ] || fail "tune: $kept evaluations kept"
grep -q '"status": "interrupted"' "$work/t_cut/tune.json" || fail "tune: tune.json does not say interrupted"
budget=(--set stop.evaluations=$((kept + 3)))
"${tune[@]}" "${budget[@]}" --out "$work/t_whole" > /dev/null 2>&1 || fail "tune, one process"
"$mpiexec" -np 2 "${tune[@]}" "${budget[@]}" --out "$work/t_cut" > "$work/t_resume.log" 2>&1 ||
  fail "tune resume: $(tail -5 "$work/t_resume.log")"
cmp "$work/t_whole/tune.json" "$work/t_cut/tune.json" || fail "tune: the resumed tune.json differs"

# 64 points: two batches at -np 2 (a batch's runs fill the 2 slots 32 times over), so the
# signal comes while the second runs, after the first's rows are logged.
sweep=("$wormtune" sweep "$source/configs/ci/sweep_small.yaml" --set "design.levels=[8, 8]" --set base.sim.duration_s=8
       --set base.pipe.length_m=2 --jobs 1 --quiet --no-plots)
"${sweep[@]}" --out "$work/s_whole" > /dev/null 2>&1 || fail "sweep, one process"
interrupt s_cut '[ $(rows "$work/s_cut/sweep.csv") -ge 1 ]' ranks TERM "${sweep[@]}"
check s_cut 130 $?
kept=$(rows "$work/s_cut/sweep.csv")
[ "$kept" -ge 1 ] && [ "$kept" -lt 64 ] || fail "sweep: $kept of 64 points kept"
"${sweep[@]}" --out "$work/s_cut" > "$work/s_resume.log" 2>&1 || fail "sweep resume: $(tail -5 "$work/s_resume.log")"
/usr/bin/python3 "$here/same_outputs.py" "$work/s_whole" "$work/s_cut" > /dev/null || fail "sweep: the resumed outputs differ"

printf 'base:\n  sim: {duration_s: 5}\nruns:\n  - {name: C, paper: C, controller: {type: shc_feedback}}\n' > "$work/plan.yaml"
reproduce=("$wormtune" reproduce "$work/plan.yaml" --seeds 3 --jobs 1 --quiet --no-plots)
"${reproduce[@]}" --out "$work/r_whole" > /dev/null 2>&1 || fail "reproduce, one process"
interrupt r_cut '[ $(summaries "$work/r_cut") -ge 1 ]' rank0 TERM "${reproduce[@]}"
check r_cut 130 $?
kept=$(summaries "$work/r_cut")
[ "$kept" -ge 1 ] && [ "$kept" -lt 6 ] || fail "reproduce: $kept of 6 runs kept"
"${reproduce[@]}" --out "$work/r_cut" > "$work/r_resume.log" 2>&1 || fail "reproduce resume"
cmp "$work/r_whole/comparison.json" "$work/r_cut/comparison.json" || fail "reproduce: the resumed comparison differs"
# Rank 1 is signalled once rank 0 has made every run's directory, as it hands out the
# first batches: a worker takes up to a few hundred ms to answer (its running run's files
# are rendered and sent first), longer than the rest of this plan once under way.
interrupt r1_cut '[ $(ls -d "$work/r1_cut"/C_seed* 2> /dev/null | wc -l) -ge 6 ]' rank1 TERM "${reproduce[@]}"
check r1_cut 130 $?
kept=$(summaries "$work/r1_cut")
[ "$kept" -lt 6 ] || fail "reproduce, rank 1 signalled: $kept of 6 runs kept"
"${reproduce[@]}" --out "$work/r1_cut" > "$work/r1_resume.log" 2>&1 || fail "reproduce resume, rank 1 signalled"
cmp "$work/r_whole/comparison.json" "$work/r1_cut/comparison.json" ||
  fail "reproduce, rank 1 signalled: the resumed comparison differs"
echo "mpirun jobs stopped cleanly at a signal and resumed to the one process's result"
