# ctest helper (cmake -P): reruns a run from its config.resolved.yaml and checks that it is
# the same run, bit for bit: series.csv and controller_trace.csv byte-identical, and
# summary.json and config.resolved.yaml identical but for the wall time and the output
# directory. Inputs (-D): WORMTUNE, RUN_DIR (the first run's output), WORK_DIR.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK_DIR}")
execute_process(COMMAND "${WORMTUNE}" simulate "${RUN_DIR}/config.resolved.yaml" --quiet --out "${WORK_DIR}"
                RESULT_VARIABLE code OUTPUT_QUIET ERROR_VARIABLE stderr)
if(NOT code STREQUAL "0")
  message(FATAL_ERROR "rerun exited with ${code}: ${stderr}")
endif()
foreach(file series.csv controller_trace.csv)
  if(EXISTS "${RUN_DIR}/${file}" OR EXISTS "${WORK_DIR}/${file}")
    file(SHA256 "${RUN_DIR}/${file}" first)
    file(SHA256 "${WORK_DIR}/${file}" again)
    if(NOT first STREQUAL again)
      message(FATAL_ERROR "${file} differs between the run and its rerun")
    endif()
  endif()
endforeach()
# `what` is a regex for the lines allowed to differ.
function(expect_same_but file what)
  file(READ "${RUN_DIR}/${file}" first)
  file(READ "${WORK_DIR}/${file}" again)
  string(REGEX REPLACE "${what}[^\n]*" "" first "${first}")
  string(REGEX REPLACE "${what}[^\n]*" "" again "${again}")
  if(NOT first STREQUAL again)
    message(FATAL_ERROR "${file} differs between the run and its rerun (beyond ${what})")
  endif()
endfunction()
expect_same_but(summary.json "\"wall_time_s\"")
expect_same_but(config.resolved.yaml "  dir:")
