# The wormtune command-line tool: main.cc plus one cmd_<name>.cc per subcommand.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(wormtune ${cli_sources})
target_link_libraries(wormtune PRIVATE wormtune_io wormtune_optim CLI11::CLI11)
target_compile_definitions(wormtune PRIVATE WORMTUNE_VERSION="${PROJECT_VERSION}")

# add_cli_test(NAME ARGS arg... EXIT code [CONFIG_YAML text] [STDOUT regex...] [STDERR regex...])
# runs wormtune with ARGS and checks its exact exit code and that its output matches every
# regex. CONFIG_YAML is written to a config file; @CONFIG@ and @WORK_DIR@ in ARGS name that
# file and the test's scratch directory.
function(add_cli_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "" "EXIT;CONFIG_YAML" "ARGS;STDOUT;STDERR")
  add_test(NAME cli_${name}
           COMMAND ${CMAKE_COMMAND} -DWORMTUNE=$<TARGET_FILE:wormtune>
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_tests/${name}
                   -DEXPECT_EXIT=${arg_EXIT} "-DCONFIG_YAML=${arg_CONFIG_YAML}"
                   "-DARGS=${arg_ARGS}" "-DEXPECT_STDOUT=${arg_STDOUT}"
                   "-DEXPECT_STDERR=${arg_STDERR}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_exit.cmake)
endfunction()

add_cli_test(help ARGS --help EXIT 0 STDOUT "earthworm" "simulate")
add_cli_test(simulate_help ARGS simulate --help EXIT 0
             STDOUT "--set" "--out" "--quiet" "Exit codes" "summary\\.json" "README")
add_cli_test(no_command EXIT 2 STDERR "subcommand")
add_cli_test(unknown_option ARGS simulate @CONFIG@ --bogus EXIT 2 STDERR "--bogus")
add_cli_test(missing_config ARGS simulate @WORK_DIR@/absent.yaml EXIT 2 STDERR "absent\\.yaml")
add_cli_test(unknown_key CONFIG_YAML "body: {segmnts: 12}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 2
             STDERR "body\\.segmnts" "config\\.yaml")
add_cli_test(set_unknown_key CONFIG_YAML "seed: 7"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out --set sim.bogus=1 EXIT 2
             STDERR "sim\\.bogus")
add_cli_test(set_bad_value CONFIG_YAML "seed: 7"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out --set sim.duration_s=soon EXIT 2
             STDERR "sim\\.duration_s")

# shc-analyze: the SHC network of the paper config; the JSON it writes is checked by a
# second test that needs the first (a fixture).
add_cli_test(shc_analyze_paper
             ARGS shc-analyze ${CMAKE_SOURCE_DIR}/configs/paper_sine_narrowing.yaml --sim-time 20
                  --out @WORK_DIR@/shc.json
             EXIT 0 STDOUT "lambda_u" "Stone-Holmes" "dwell above" "onset interval" "Euler-Maruyama")
set_tests_properties(cli_shc_analyze_paper PROPERTIES FIXTURES_SETUP shc_analyze_json)
add_test(NAME cli_shc_analyze_paper_json
         COMMAND ${CMAKE_COMMAND} -E cat
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/shc_analyze_paper/shc.json)
set_tests_properties(cli_shc_analyze_paper_json PROPERTIES
                     FIXTURES_REQUIRED shc_analyze_json
                     PASS_REGULAR_EXPRESSION "\"predicted\": {[^}]*\"dwell_above_threshold_s\": 0\\.[0-9]+")
add_cli_test(shc_analyze_help ARGS shc-analyze --help EXIT 0
             STDOUT "Stone-Holmes" "saddle" "AMBIGUOUS" "controller\\.sine\\.waves" "Exit codes")
add_cli_test(shc_analyze_bad_set CONFIG_YAML "seed: 7"
             ARGS shc-analyze @CONFIG@ --set controller.shc.gamma=strong EXIT 2
             STDERR "controller\\.shc\\.gamma")
