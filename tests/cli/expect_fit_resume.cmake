# ctest helper (cmake -P): a fit-sine job, interrupted, resumes. Runs fit-sine on two
# threads, removes one run's summary.json (as a job stopped during that run leaves it:
# the runner writes it last), reruns on one thread into the same directory, and checks
# that the rerun skips every other run, runs that one again, and writes the same fit.json
# and loop.json, byte for byte; then that a fit without the loop leaves no loop files, and
# that without --keep-series a finished job leaves no runs' series.csv (the rerun then
# simulates again, to the same fit.json).
# Inputs (-D): WORMTUNE, WORK_DIR.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
file(WRITE "${WORK_DIR}/config.yaml" "sim: {duration_s: 8}\n")
set(out "${WORK_DIR}/out")
function(fit_sine jobs)
  execute_process(COMMAND "${WORMTUNE}" fit-sine "${WORK_DIR}/config.yaml" --seeds 2 --no-plots --jobs ${jobs}
                          --out "${out}" --keep-series ${ARGN}
                  RESULT_VARIABLE code OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT code STREQUAL "0")
    message(FATAL_ERROR "fit-sine --jobs ${jobs} exited with ${code}:\n${stdout}\n${stderr}")
  endif()
  set(stdout "${stdout}" PARENT_SCOPE)
  set(stderr "${stderr}" PARENT_SCOPE)
endfunction()

fit_sine(2)
if(stderr MATCHES "skip" OR stdout MATCHES "done before")
  message(FATAL_ERROR "the first run skipped runs:\n${stdout}\n${stderr}")
endif()
file(READ "${out}/fit.json" fit_first)
file(READ "${out}/loop.json" loop_first)
file(REMOVE "${out}/runs/fitted_sine_straight_offset1/summary.json")

fit_sine(1)
foreach(run source_straight_seed1 source_straight_seed2 fitted_sine_straight_offset0)
  if(NOT stderr MATCHES "runs/${run}: skip, done before \\(ok\\)")
    message(FATAL_ERROR "the rerun did not skip ${run}:\n${stderr}")
  endif()
endforeach()
if(NOT stderr MATCHES "runs/fitted_sine_straight_offset1: ok, [0-9.]+ s")
  message(FATAL_ERROR "the rerun did not run fitted_sine_straight_offset1 again:\n${stderr}")
endif()
if(NOT stdout MATCHES "3 run\\(s\\) done before with the same config, not rerun")
  message(FATAL_ERROR "the rerun does not report its 3 skipped runs:\n${stdout}")
endif()
file(READ "${out}/fit.json" fit_again)
file(READ "${out}/loop.json" loop_again)
if(NOT fit_first STREQUAL fit_again)
  message(FATAL_ERROR "fit.json differs after the resume")
endif()
if(NOT loop_first STREQUAL loop_again)
  message(FATAL_ERROR "loop.json differs after the resume")
endif()
# The same fit without the loop into that directory leaves no loop.json or loop.md of the
# earlier run beside its fit.json (issue 22, item 4).
execute_process(COMMAND "${WORMTUNE}" fit-sine "${WORK_DIR}/config.yaml" --seeds 2 --no-plots --no-loop --out "${out}"
                RESULT_VARIABLE code OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
if(NOT code STREQUAL "0" OR NOT EXISTS "${out}/fit.json")
  message(FATAL_ERROR "fit-sine --no-loop exited with ${code}:\n${stdout}\n${stderr}")
endif()
foreach(stale loop.json loop.md)
  if(EXISTS "${out}/${stale}")
    message(FATAL_ERROR "fit-sine --no-loop left the earlier run's ${stale}")
  endif()
endforeach()

# Without --keep-series: the series go once the job has read them, and the job reruns them.
execute_process(COMMAND "${WORMTUNE}" fit-sine "${WORK_DIR}/config.yaml" --seeds 2 --no-plots --out "${out}_lean"
                RESULT_VARIABLE code OUTPUT_QUIET ERROR_QUIET)
file(GLOB_RECURSE left "${out}_lean/runs/*/series.csv")
file(GLOB_RECURSE summaries "${out}_lean/runs/*/summary.json")
if(NOT code STREQUAL "0" OR left OR NOT summaries)
  message(FATAL_ERROR "fit-sine without --keep-series (exit ${code}) left series: ${left}")
endif()
file(READ "${out}_lean/fit.json" fit_lean)
string(REPLACE "${out}_lean" "${out}" fit_lean "${fit_lean}")
if(NOT fit_lean STREQUAL fit_first)
  message(FATAL_ERROR "fit.json differs without --keep-series")
endif()
