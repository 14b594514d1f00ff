find_package(GTest REQUIRED)
include(GoogleTest)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
# The tests' scratch files (testing::TempDir) live in the build directory: in a shared /tmp
# two builds running the same test (Release and sanitizer, two checkouts) removed each
# other's directories.
set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch)
file(MAKE_DIRECTORY ${scratch})
foreach(src ${test_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE wormtune_core GTest::gtest_main)
  if(TARGET wormtune_io)
    target_link_libraries(${name} PRIVATE wormtune_io)
  endif()
  if(TARGET wormtune_optim)
    target_link_libraries(${name} PRIVATE wormtune_optim)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT TEST_TMPDIR=${scratch})
endforeach()

# The config fuzzer: WORMTUNE_FUZZ_COUNT mutants of every job file in configs/ (see
# tests/fuzz_configs.py), on both cores; then its checks against a wormtune that misbehaves.
set(WORMTUNE_FUZZ_COUNT 2000 CACHE STRING "mutants the config fuzzer runs in ctest")
execute_process(COMMAND /usr/bin/python3 -c "import yaml" RESULT_VARIABLE pyyaml_missing OUTPUT_QUIET ERROR_QUIET)
if(pyyaml_missing EQUAL 0)
  set(fuzz /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_configs.py --configs ${PROJECT_SOURCE_DIR}/configs
      --keep ${CMAKE_CURRENT_BINARY_DIR}/fuzz_failures)
  add_test(NAME fuzz_configs COMMAND ${fuzz} --wormtune $<TARGET_FILE:wormtune> --count ${WORMTUNE_FUZZ_COUNT})
  set_tests_properties(fuzz_configs PROPERTIES PROCESSORS 2 TIMEOUT 1500)
  # The mutants that once failed (tests/fuzz_corpus/<kind>/), replayed as they are.
  add_test(NAME fuzz_corpus COMMAND ${fuzz} --wormtune $<TARGET_FILE:wormtune>
                                    --corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus)
  set_tests_properties(fuzz_corpus PROPERTIES PASS_REGULAR_EXPRESSION "replayed: [0-9]+ passed, 0 failed")
  add_test(NAME fuzz_corpus_finds_crash
           COMMAND ${CMAKE_COMMAND} -E env FAKE_WORMTUNE=crash
                   ${fuzz} --wormtune ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_fake_wormtune.sh
                   --corpus ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_corpus --timeout 2)
  set_tests_properties(fuzz_corpus_finds_crash PROPERTIES
                       PASS_REGULAR_EXPRESSION "FAIL gait/[^\n]*killed by signal 11.*replayed: 0 passed, [1-9][0-9]* failed")
  foreach(mode_and_finding "crash;killed by signal 11" "hang;no exit within the timeout" "exit1;exit code 1"
          "nan;non-finite number in summary.json: .speed_mps" "unnamed;exit 2 without the file and a key"
          "nofile;exit 0 without summary.json")
    list(GET mode_and_finding 0 mode)
    list(GET mode_and_finding 1 finding)
    add_test(NAME fuzz_configs_finds_${mode}
             COMMAND ${CMAKE_COMMAND} -E env FAKE_WORMTUNE=${mode}
                     ${fuzz} --wormtune ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_fake_wormtune.sh --count 5 --timeout 2)
    set_tests_properties(fuzz_configs_finds_${mode} PROPERTIES PASS_REGULAR_EXPRESSION "FAIL mutant .*${finding}")
  endforeach()
  # The resume mutants: a tuning whose resume does not end as the uninterrupted run did, and
  # a plan whose resume leaves a run's summary.json other than it was (comparison.json the same).
  add_test(NAME fuzz_configs_finds_forgetful
           COMMAND ${CMAKE_COMMAND} -E env FAKE_WORMTUNE=forgetful
                   ${fuzz} --wormtune ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_fake_wormtune.sh --count 0 --resumes 2 --timeout 5)
  set_tests_properties(fuzz_configs_finds_forgetful PROPERTIES PASS_REGULAR_EXPRESSION
                       "FAIL resume mutant 0 .*SIG.*the resumed tune.json differs.*FAIL resume mutant 1 .*byte.*the resumed C_seed1/summary.json differs")
endif()

# The command-line tool, run as a user runs it.
add_subdirectory(cli)

# Controller D's tests read the committed paper gait (results/gait/paper_095Hz).
target_compile_definitions(test_gait_follower PRIVATE WORMTUNE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
