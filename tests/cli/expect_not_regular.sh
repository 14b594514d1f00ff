#!/bin/bash
# Inputs that are not regular files are refused at once, naming the file (exit 2): a job
# whose base: is a directory (it ran on the default config) or a FIFO (it blocked), and
# /dev/zero as a job or plan (read for gigabytes), a FIFO as a sweep's job, a FIFO as a
# result file compare reads or a run directory's file fit-sine reads (each blocked).
# Usage: expect_not_regular.sh WORMTUNE SOURCE_DIR WORK_DIR
set -u
wormtune=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work/a_dir"
fail() { echo "FAIL: $*"; exit 1; }
mkfifo "$work/fifo"
printf 'base: %s\nparameters:\n  - {key: controller.sine.amplitude_N, lower: 20, upper: 80}\nobjective: speed\nstop: {evaluations: 2}\n' \
  "$work/a_dir" > "$work/job_dir.yaml"
printf 'base: %s\nparameters:\n  - {key: controller.sine.amplitude_N, lower: 20, upper: 80}\nobjective: speed\nstop: {evaluations: 2}\n' \
  "$work/fifo" > "$work/job_fifo.yaml"
refused() {  # refused NAME PATTERN ARGS...
  timeout -k 2 20 "$wormtune" "${@:3}" > "$work/$1.log" 2>&1
  local code=$?
  [ $code -eq 2 ] || fail "$1: exit $code, expected 2 ($(head -c 300 "$work/$1.log"))"
  grep -q "$2" "$work/$1.log" || fail "$1 does not say '$2': $(head -c 300 "$work/$1.log")"
}
refused base_dir "a_dir: not a regular file" tune "$work/job_dir.yaml" --quiet --no-plots --out "$work/out_dir"
refused base_fifo "fifo: not a regular file" tune "$work/job_fifo.yaml" --quiet --no-plots --out "$work/out_fifo"
refused tune_zero "/dev/zero: cannot read job file: not a regular file" tune /dev/zero --quiet --no-plots --out "$work/o1"
refused reproduce_zero "/dev/zero: cannot read plan file: not a regular file" reproduce /dev/zero --no-plots --out "$work/o2"
refused gait_zero "/dev/zero: cannot read job file: not a regular file" gait /dev/zero --no-plots --out "$work/o3"
refused sweep_zero "/dev/zero: cannot read job file: not a regular file" sweep /dev/zero --no-plots --out "$work/o4"
refused sweep_fifo "fifo: cannot read job file: not a regular file" sweep "$work/fifo" --no-plots --out "$work/o5"
# compare of a result directory whose result file is a FIFO (it blocked), and fit-sine of a
# run directory whose series.csv, controller_trace.csv or summary.json is one.
for file in tune.json summary.json sweep.json gait.json; do
  mkdir -p "$work/compare_${file%.json}" && mkfifo "$work/compare_${file%.json}/$file"
  refused "compare_${file%.json}" "compare_${file%.json}/$file: cannot read result file: not a regular file" \
    compare "$work/compare_${file%.json}" --out "$work/o_compare_${file%.json}"
done
for file in series.csv controller_trace.csv summary.json; do
  run=$work/run_${file%.*}
  mkdir -p "$run" && cp "$src/configs/paper_shc_narrowing.yaml" "$run/config.resolved.yaml" && mkfifo "$run/$file"
  refused "fit_${file%.*}" "run_${file%.*}/$file: cannot read it: not a regular file" \
    fit-sine "$run" --no-loop --no-plots --quiet --out "$work/o_fit_${file%.*}"
done
echo "every input that is not a regular file was refused"
