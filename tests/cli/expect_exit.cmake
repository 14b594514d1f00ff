# ctest helper (cmake -P): runs wormtune and checks its exact exit code and its output.
# Inputs (-D): WORMTUNE, WORK_DIR, EXPECT_EXIT, CONFIG_YAML, ARGS, EXPECT_STDOUT and
# EXPECT_STDERR (lists of regexes that must all match). See add_cli_test in CMakeLists.txt.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(config "${WORK_DIR}/config.yaml")
file(WRITE "${config}" "${CONFIG_YAML}\n")
string(REPLACE "@CONFIG@" "${config}" ARGS "${ARGS}")
string(REPLACE "@WORK_DIR@" "${WORK_DIR}" ARGS "${ARGS}")

execute_process(COMMAND "${WORMTUNE}" ${ARGS}
                RESULT_VARIABLE code OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
list(JOIN ARGS " " command_line)
set(context "wormtune ${command_line}\n--- stdout:\n${stdout}\n--- stderr:\n${stderr}")

if(NOT code STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "exit code ${code}, expected ${EXPECT_EXIT}: ${context}")
endif()
function(expect_matches stream text patterns)
  foreach(pattern IN LISTS patterns)
    if(NOT text MATCHES "${pattern}")
      message(FATAL_ERROR "${stream} does not match '${pattern}': ${context}")
    endif()
  endforeach()
endfunction()
expect_matches(stdout "${stdout}" "${EXPECT_STDOUT}")
expect_matches(stderr "${stderr}" "${EXPECT_STDERR}")
