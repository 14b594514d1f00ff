# docs/configuration.md holds the table `wormtune config --defaults --markdown` prints,
# line for line; and the commented YAML of `config --defaults` loads as a config.
# cmake -DWORMTUNE=... -DDOC=docs/configuration.md -DWORK_DIR=... -P expect_config_reference.cmake
file(MAKE_DIRECTORY ${WORK_DIR})
execute_process(COMMAND ${WORMTUNE} config --defaults --markdown OUTPUT_VARIABLE table RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "config --defaults --markdown exited ${rc}")
endif()
file(READ ${DOC} doc)
string(FIND "${doc}" "${table}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${DOC} does not hold the current table; paste the output of\n"
                      "  wormtune config --defaults --markdown\ninto it:\n${table}")
endif()
execute_process(COMMAND ${WORMTUNE} config --defaults OUTPUT_FILE ${WORK_DIR}/defaults.yaml RESULT_VARIABLE rc)
execute_process(COMMAND ${WORMTUNE} simulate ${WORK_DIR}/defaults.yaml --set sim.duration_s=0.05 --quiet
                        --out ${WORK_DIR}/run RESULT_VARIABLE rc2 OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT rc2 EQUAL 0)
  message(FATAL_ERROR "the printed defaults do not run (${rc}, ${rc2}): ${err}")
endif()
