#!/bin/bash
# SIGINT and SIGTERM stop every job kind cleanly (exit 130, "run the same command again to
# resume") at a random-enough moment, and the resume ends as an uninterrupted run did:
# reproduce and fit-sine in the middle of their runs, tune in its robustness stage (whose
# evaluations the resume keeps), sweep between its points, simulate in its run (which then
# writes nothing).
# Usage: expect_interrupts.sh WORMTUNE WORK_DIR [RAISE_LIB]
# RAISE_LIB is given only where the build catches signals before main (glibc: CMake's
# WORMTUNE_GLIBC); without it the case of a signal before main is left out.
set -u
wormtune=$1 work=$2 raise_lib=${3:-}
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
said() { grep -q "interrupted: .*run the same command again to resume" "$1" || fail "$1 does not say so: $(cat "$1")"; }

. "$(dirname "$0")/while_stopped.sh"  # interrupt LOG CONDITION SIGNAL COMMAND...
summaries() { find "$1" -name summary.json 2> /dev/null | wc -l; }

# reproduce: 8 runs, one at a time; interrupted after two.
printf 'base:\n  sim: {duration_s: 5}\nruns:\n  - {name: C, paper: C, controller: {type: shc_feedback}}\n' > "$work/plan.yaml"
reproduce=("$wormtune" reproduce "$work/plan.yaml" --seeds 4 --jobs 1 --no-plots --out)
"${reproduce[@]}" "$work/r_whole" > "$work/r_whole.log" 2>&1 || fail "reproduce: $(cat "$work/r_whole.log")"
interrupt "$work/r_cut.log" '[ $(summaries "$work/r_cut") -ge 2 ]' INT "${reproduce[@]}" "$work/r_cut"; code=$?
[ $code -eq 130 ] || fail "reproduce: exit $code after SIGINT, expected 130 ($(cat "$work/r_cut.log"))"
said "$work/r_cut.log"
[ "$(summaries "$work/r_cut")" -lt 8 ] || fail "reproduce: SIGINT came after the end"
"${reproduce[@]}" "$work/r_cut" > "$work/r_resume.log" 2>&1 || fail "reproduce resume: $(cat "$work/r_resume.log")"
grep -q "skip, done before" "$work/r_resume.log" || fail "reproduce resume skipped nothing"
cmp "$work/r_whole/comparison.json" "$work/r_cut/comparison.json" || fail "reproduce: the resumed comparison differs"

# fit-sine: two source runs, then the loop's six; interrupted after the first.
printf 'sim: {duration_s: 8}\n' > "$work/source.yaml"
fit=("$wormtune" fit-sine "$work/source.yaml" --seeds 2 --jobs 1 --no-plots --out)
"${fit[@]}" "$work/f_whole" > "$work/f_whole.log" 2>&1 || fail "fit-sine: $(cat "$work/f_whole.log")"
interrupt "$work/f_cut.log" '[ $(summaries "$work/f_cut") -ge 1 ]' INT "${fit[@]}" "$work/f_cut"; code=$?
[ $code -eq 130 ] || fail "fit-sine: exit $code after SIGINT, expected 130 ($(cat "$work/f_cut.log"))"
said "$work/f_cut.log"
[ -f "$work/f_cut/loop.json" ] && fail "fit-sine: SIGINT came after the end"
"${fit[@]}" "$work/f_cut" > "$work/f_resume.log" 2>&1 || fail "fit-sine resume: $(cat "$work/f_resume.log")"
for file in fit.json loop.json; do
  cmp "$work/f_whole/$file" "$work/f_cut/$file" || fail "fit-sine: the resumed $file differs"
done

# tune: SIGTERM in the robustness stage, once its first check has logged one evaluation.
job=$(dirname "$0")/../../configs/ci/tune_shc.yaml
tune=("$wormtune" tune "$job" --jobs 1 --quiet --no-plots --out)
"${tune[@]}" "$work/t_whole" > "$work/t_whole.log" 2>&1 || fail "tune: $(cat "$work/t_whole.log")"
interrupt "$work/t_cut.log" '[ "$(cat "$work/t_cut/robustness_fresh_seeds.csv" 2> /dev/null | wc -l)" -ge 2 ]' TERM \
  "${tune[@]}" "$work/t_cut"; code=$?
[ $code -eq 130 ] || fail "tune: exit $code after SIGTERM in the robustness stage, expected 130 ($(cat "$work/t_cut.log"))"
grep -q '"status": "interrupted"' "$work/t_cut/tune.json" || fail "tune: tune.json does not say interrupted"
[ -f "$work/t_cut/best_config.yaml" ] && fail "tune: an interrupted tuning wrote best_config.yaml"
grep "results in" "$work/t_cut.log" | grep -q best_config && fail "tune names a best_config.yaml it did not write"
logged=$(head -2 "$work/t_cut/robustness_fresh_seeds.csv")
"${tune[@]}" "$work/t_cut" > "$work/t_resume.log" 2>&1 || fail "tune resume: $(cat "$work/t_resume.log")"
cmp "$work/t_whole/tune.json" "$work/t_cut/tune.json" || fail "tune: the resumed tune.json differs"
[ "$(head -2 "$work/t_cut/robustness_fresh_seeds.csv")" = "$logged" ] || fail "tune: the robustness row was not kept"
[ "$(wc -l < "$work/t_cut/robustness_fresh_seeds.csv")" -eq 3 ] || fail "tune: the robustness log is not the best's and the start's rows"

# tune in its first moments. A signal before main, while the shared libraries' static
# constructors run (some 70 ms, libpagmo's the longest; the loader's own 2-4 ms before them
# keep the default action, 143), is caught from the executable's .preinit_array, which runs
# first: RAISE_LIB raises SIGTERM from such a constructor (preloaded), and the tuning stops
# (130) as at any later moment. Then SIGTERM once job.json is written (the lock, the job,
# the first evaluations): it stops (130) or has finished (0). Every file is whole either
# way, and the resume ends as the uninterrupted tuning did.
early=("$wormtune" tune "$job" --jobs 1 --quiet --no-plots --set stop.evaluations=3 --out)
"${early[@]}" "$work/e_whole" > "$work/e_whole.log" 2>&1 || fail "tune: $(cat "$work/e_whole.log")"
# early_end NAME CODE: the checks on a tuning WORK/NAME that ended with CODE after an early SIGTERM.
early_end() {
  local cut=$work/$1 code=$2
  [ $code -eq 130 ] && said "$cut.log"
  for file in job.json tune.json; do
    [ -f "$cut/$file" ] && ! python3 -m json.tool "$cut/$file" > /dev/null && fail "tune: $file torn by SIGTERM ($1)"
  done
  [ $code -ne 0 ] && [ -f "$cut/best_config.yaml" ] && fail "tune: SIGTERM ($1) left a best_config.yaml"
  "${early[@]}" "$cut" > "$cut.resume.log" 2>&1 || fail "tune resume after SIGTERM ($1): $(cat "$cut.resume.log")"
  cmp "$work/e_whole/tune.json" "$cut/tune.json" || fail "tune: resumed after SIGTERM ($1), tune.json differs"
}
if [ -n "$raise_lib" ]; then
  LD_PRELOAD=$raise_lib ASAN_OPTIONS=${ASAN_OPTIONS:+$ASAN_OPTIONS:}verify_asan_link_order=0 \
    "${early[@]}" "$work/e_preinit" > "$work/e_preinit.log" 2>&1; code=$?
  [ $code -eq 130 ] || fail "tune: exit $code after SIGTERM from a library's constructor, expected 130 ($(cat "$work/e_preinit.log"))"
  early_end e_preinit $code
fi
interrupt "$work/e_started.log" '[ -f "$work/e_started/job.json" ]' TERM "${early[@]}" "$work/e_started"; code=$?
[ $code -eq 130 ] || [ $code -eq 0 ] || fail "tune: exit $code after SIGTERM once job.json was written, expected 130 or 0 ($(cat "$work/e_started.log"))"
early_end e_started $code
echo "early SIGTERMs to tune: before main ${raise_lib:+130, }after job.json $code"

# A command that does not stop cleanly keeps the default action, though main caught the
# signals until it knew the command: bench ends at SIGTERM (143).
"$wormtune" bench --skip-reproduction --skip-objective > "$work/bench.log" 2>&1 &
pid=$!
sleep 0.3
kill -TERM $pid
wait $pid
code=$?
[ $code -eq 143 ] || fail "bench: exit $code after SIGTERM, expected 143 (the default action)"

# sweep: 24 points, one at a time; SIGINT once two are in sweep.csv.
sweep=("$wormtune" sweep "$(dirname "$0")/../../configs/ci/sweep_small.yaml" --set "design.levels=[6, 4]" --jobs 1
       --quiet --no-plots --out)
"${sweep[@]}" "$work/w_whole" > "$work/w_whole.log" 2>&1 || fail "sweep: $(cat "$work/w_whole.log")"
interrupt "$work/w_cut.log" '[ "$(cat "$work/w_cut/sweep.csv" 2> /dev/null | wc -l)" -ge 3 ]' INT "${sweep[@]}" "$work/w_cut"
code=$?
[ $code -eq 130 ] || fail "sweep: exit $code after SIGINT, expected 130 ($(cat "$work/w_cut.log"))"
said "$work/w_cut.log"
grep -q '"status": "interrupted"' "$work/w_cut/sweep.json" || fail "sweep: SIGINT came after the end"
"${sweep[@]}" "$work/w_cut" > "$work/w_resume.log" 2>&1 || fail "sweep resume: $(cat "$work/w_resume.log")"
for file in sweep.csv sweep.json; do
  cmp "$work/w_whole/$file" "$work/w_cut/$file" || fail "sweep: the resumed $file differs"
done

# simulate: SIGINT in a long run, which then writes no summary.json.
printf 'sim: {duration_s: 600}\npipe: {length_m: 100}\n' > "$work/long.yaml"  # not out of the pipe within ms
interrupt "$work/s_cut.log" 'grep -q "t = 1.0 s" "$work/s_cut.log"' INT "$wormtune" simulate "$work/long.yaml" --out "$work/s_cut"
code=$?
[ $code -eq 130 ] || fail "simulate: exit $code after SIGINT, expected 130 ($(cat "$work/s_cut.log"))"
said "$work/s_cut.log"
[ -f "$work/s_cut/summary.json" ] && fail "simulate: an interrupted run wrote summary.json"
echo "every job kind stopped cleanly at a signal and resumed to the uninterrupted result"
