# The wormtune command-line tool: main.cc plus one cmd_<name>.cc per subcommand.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(wormtune ${cli_sources})
target_link_libraries(wormtune PRIVATE wormtune_io CLI11::CLI11)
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
