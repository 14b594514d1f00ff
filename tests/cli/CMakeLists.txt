# The command-line tool's tests: each runs wormtune and checks its exit code, output and
# files (the helpers beside this file).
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
             STDOUT "--set" "--out" "--quiet" "Exit codes" "summary\\.json" "docs/configuration\\.md")
add_cli_test(bench_help ARGS bench --help EXIT 0 STDOUT "--repeats [^ ]*=3" "--sizes .*=\\[12,24,48,96,150\\]" "Exit codes")
# --jobs defaults to the cores the process may run on (taskset, Slurm's or mpirun's binding).
find_program(TASKSET taskset)
if(TASKSET)
  add_test(NAME cli_jobs_default_affinity COMMAND ${TASKSET} -c 0 $<TARGET_FILE:wormtune> reproduce --help)
  set_tests_properties(cli_jobs_default_affinity PROPERTIES PASS_REGULAR_EXPRESSION "the cores it may run on, 1 here")
endif()
add_cli_test(no_command EXIT 2 STDERR "subcommand")
# A misspelt command is named, with the nearest one; --jobs 0 says its range plainly.
add_cli_test(unknown_command ARGS simulte configs/x.yaml EXIT 2
             STDERR "^error: unknown command 'simulte' \\(did you mean 'simulate'\\?\\); the commands are simulate, ")
add_cli_test(unknown_command_far ARGS frobnicate EXIT 2 STDERR "^error: unknown command 'frobnicate'; the commands are")
add_cli_test(unknown_command_merge ARGS merge results/sweep EXIT 2
             STDERR "^error: unknown command 'merge'; to merge the shards of a plan or a sweep, run the same command without --shard;")
# --version says whether this build has the MPI backend.
if(MPI_CXX_FOUND)
  add_cli_test(version ARGS --version EXIT 0 STDOUT "^[0-9]+\\.[0-9]+\\.[0-9]+ \\(with MPI \\(Open MPI v[0-9.]+\\)\\)\n$")
else()
  add_cli_test(version ARGS --version EXIT 0 STDOUT "^[0-9]+\\.[0-9]+\\.[0-9]+ \\(without MPI\\)\n$")
endif()
add_cli_test(reproduce_jobs_zero ARGS reproduce --jobs 0 EXIT 2 STDERR "^--jobs: Value 0 not in range 1 to 1024\n")
add_cli_test(tune_jobs_zero ARGS tune ${PROJECT_SOURCE_DIR}/configs/ci/tune_sine.yaml --jobs 0 EXIT 2
             STDERR "^--jobs: Value 0 not in range 1 to 1024\n")
# config --defaults: every key with its default and comment; docs/configuration.md holds its table.
add_cli_test(config_defaults ARGS config --defaults EXIT 0
             STDOUT "  segments: 12   # n rhombus segments, n \\+ 1 nodes; node 0 is the tail; an integer in \\[3, 10000\\]"
                    "  type: sine   # sine \\(A\\)" "  every_s: 0.01   # time-series interval")
add_cli_test(config_needs_defaults ARGS config EXIT 2 STDERR "--defaults is required")
add_test(NAME cli_config_reference_current
         COMMAND ${CMAKE_COMMAND} -DWORMTUNE=$<TARGET_FILE:wormtune> -DDOC=${PROJECT_SOURCE_DIR}/docs/configuration.md
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_tests/config_reference
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_config_reference.cmake)
# Job keys get did-you-mean as config keys do.
add_cli_test(tune_job_key_misspelt CONFIG_YAML "paramters: []" ARGS tune @CONFIG@ EXIT 2
             STDERR "paramters: unknown key \\(did you mean 'parameters'\\?\\); allowed at the top: base, ")
add_cli_test(tune_set_key_misspelt ARGS tune ${PROJECT_SOURCE_DIR}/configs/ci/tune_sine.yaml --set polsh.evaluations=3
             EXIT 2 STDERR "polsh.evaluations: unknown key \\(did you mean 'polish'\\?\\)")
add_cli_test(gait_job_key_misspelt CONFIG_YAML "knot: 30" ARGS gait @CONFIG@ EXIT 2
             STDERR "knot: unknown key \\(did you mean 'knots'\\?\\) \\(known: ")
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
# A run writes its files; rerunning its config.resolved.yaml is the same run, bit for bit
# (a fixture: the second test needs the first's output).
add_cli_test(simulate_run CONFIG_YAML "controller: {type: shc_feedback}\nsim: {duration_s: 0.5}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 0
             STDOUT "status +ok" "results +.*out")
set_tests_properties(cli_simulate_run PROPERTIES FIXTURES_SETUP simulate_run)
# 'wormtune simulate RUN/config.resolved.yaml' from another directory (WORK) is the run of
# the fixture that wrote RUN (under cli_tests/), bit for bit (expect_same_run.cmake).
function(add_rerun_test name fixture run work)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DWORMTUNE=$<TARGET_FILE:wormtune>
                   -DRUN_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_tests/${run}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_tests/${work}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_same_run.cmake)
  set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED ${fixture})
endfunction()
add_rerun_test(cli_simulate_rerun_is_the_same_run simulate_run simulate_run/out simulate_rerun)
# A run that fails exits with 3, says why, and still writes its summary with the reason.
add_cli_test(simulate_failure
             CONFIG_YAML "controller: {sine: {amplitude_N: 1000, clip_N: 1000, ramp_s: 0}}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 3
             STDOUT "status +length_limit" STDERR "simulation failed \\(length_limit\\): a segment was driven")
set_tests_properties(cli_simulate_failure PROPERTIES FIXTURES_SETUP simulate_failure)
add_test(NAME cli_simulate_failure_summary
         COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/simulate_failure/out/summary.json)
set_tests_properties(cli_simulate_failure_summary PROPERTIES
                     FIXTURES_REQUIRED simulate_failure
                     PASS_REGULAR_EXPRESSION "\"status\": \"length_limit\"")
# A run whose record outgrows its memory budget (lowered from 4 GiB to 1 MB for the test by
# WORMTUNE_TEST_MAX_RECORD_BYTES) stops with memory_limit, exit 3, and writes its summary.
add_cli_test(simulate_memory_limit
             CONFIG_YAML "sim: {duration_s: 20}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 3
             STDOUT "status +memory_limit" STDERR "simulation failed \\(memory_limit\\): .* beyond its 0\\.000931 GiB budget")
set_tests_properties(cli_simulate_memory_limit PROPERTIES ENVIRONMENT WORMTUNE_TEST_MAX_RECORD_BYTES=1000000
                     FIXTURES_SETUP simulate_memory_limit)
add_test(NAME cli_simulate_memory_limit_summary
         COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/simulate_memory_limit/out/summary.json)
set_tests_properties(cli_simulate_memory_limit_summary PROPERTIES FIXTURES_REQUIRED simulate_memory_limit
                     PASS_REGULAR_EXPRESSION "\"status\": \"memory_limit\"")
# Samples are taken at control ticks: an interval that is not a whole number of periods is
# rounded, and simulate says so.
add_cli_test(simulate_every_s_rounded
             CONFIG_YAML "sim: {duration_s: 0.05, control_dt_s: 0.003}\noutput: {every_s: 0.01}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 0
             STDERR "note: output\\.every_s = 0\\.01 s is not a whole number of control periods.*every 0\\.009 s")
# An empty --out is an error, not the default directory (an empty argument, which the list
# arguments of add_cli_test cannot carry).
foreach(command simulate reproduce)
  set(config_arg "")
  if(command STREQUAL "simulate")
    set(config_arg ${PROJECT_SOURCE_DIR}/configs/paper_sine_straight.yaml)
  endif()
  add_test(NAME cli_${command}_empty_out COMMAND wormtune ${command} ${config_arg} --out "")
  set_tests_properties(cli_${command}_empty_out PROPERTIES PASS_REGULAR_EXPRESSION "--out: must not be empty")
endforeach()
# An output directory that cannot be used is found before the simulation, not after it.
add_cli_test(simulate_out_is_a_file ARGS simulate @CONFIG@ --out @CONFIG@ EXIT 1
             STDERR "^error: cannot create the output directory '[^']*config\\.yaml': Not a directory")
add_cli_test(reproduce_out_is_a_file ARGS reproduce --no-plots --out @CONFIG@/results EXIT 1
             STDERR "^error: cannot create the output directory")
add_cli_test(reproduce_too_many_seeds ARGS reproduce --seeds 100000000 --no-plots --out @WORK_DIR@/out EXIT 2
             STDERR "--seeds: Value 100000000 not in range 1 to 10000")
# So is a duration, rounded up to whole periods.
add_cli_test(simulate_duration_rounded
             CONFIG_YAML "sim: {duration_s: 0.01, control_dt_s: 0.003}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 0
             STDERR "note: sim\\.duration_s = 0\\.01 s is not a whole number of control periods.*lasts up to 0\\.012 s")
# B and C need whole SHC waves of at least 4 segments: a config error, before any run.
add_cli_test(simulate_shc_partial_wave CONFIG_YAML "body: {segments: 7}\ncontroller: {type: shc}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 2
             STDERR "config\\.yaml:1: body\\.segments" "controller\\.shc\\.waves = 2")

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
             STDOUT "Stone-Holmes" "saddle" "AMBIGUOUS" "controller\\.shc\\.waves" "Exit codes")
# A simulated time whose step count overflows is refused, not reported over no intervals.
add_cli_test(shc_analyze_huge_sim_time ARGS shc-analyze ${CMAKE_SOURCE_DIR}/configs/paper_shc_narrowing.yaml --sim-time 1e16
             EXIT 2 STDERR "--sim-time: must be a number of seconds in \\(2, 1e6\\], got 1e16")
# The wave count is controller.shc.waves, whatever the sine controller's.
add_cli_test(shc_analyze_shc_waves
             CONFIG_YAML "body: {segments: 12}\ncontroller: {sine: {waves: 1}, shc: {waves: 3}}"
             ARGS shc-analyze @CONFIG@ --sim-time 4 EXIT 0 STDOUT "12 nodes, 3 waves")
add_cli_test(shc_analyze_partial_wave
             CONFIG_YAML "body: {segments: 12}\ncontroller: {shc: {waves: 5}}"
             ARGS shc-analyze @CONFIG@ EXIT 2 STDERR "body\\.segments" "controller\\.shc\\.waves")
add_cli_test(shc_analyze_bad_set CONFIG_YAML "seed: 7"
             ARGS shc-analyze @CONFIG@ --set controller.shc.gamma=strong EXIT 2
             STDERR "controller\\.shc\\.gamma")

# reproduce: bad plans, a tiny plan of two sine controllers (4 runs of 3 s), a failed run;
# then the plot script on the tiny plan's output, if Debian's Python has matplotlib.
add_cli_test(reproduce_help ARGS reproduce --help EXIT 0
             STDOUT "--jobs" "--seeds" "--no-plots" "comparison\\.json" "plots/"
                    "paper_reproduce\\.yaml" "Exit codes")
add_cli_test(reproduce_unknown_key CONFIG_YAML "seeds: [1]\nrunz: [{name: a}]"
             ARGS reproduce @CONFIG@ --out @WORK_DIR@/out EXIT 2 STDERR "config\\.yaml:2: runz")
add_cli_test(reproduce_bad_run_time_limit CONFIG_YAML "runs: [{name: a}]\nrun_time_limit_s: 0"
             ARGS reproduce @CONFIG@ --out @WORK_DIR@/out EXIT 2
             STDERR "config\\.yaml:2: run_time_limit_s: expected a time in \\(0, 1e9\\] s, got '0'")
add_cli_test(reproduce_shc_partial_wave
             CONFIG_YAML "base:\n  body: {segments: 7}\nruns:\n  - {name: B, controller: {type: shc}}"
             ARGS reproduce @CONFIG@ --out @WORK_DIR@/out --no-plots EXIT 2
             STDERR "body\\.segments" "controller\\.shc\\.waves")
add_cli_test(reproduce_tiny
             CONFIG_YAML "base:\n  body: {start_m: 0.25}\n  sim: {duration_s: 3}\n\
  output: {every_s: 0.02}\nruns:\n  - {name: A, paper: A}\n\
  - {name: wide, paper: C, controller: {sine: {amplitude_N: 80.9, offset_N: 0.9}}}"
             ARGS reproduce @CONFIG@ --out @WORK_DIR@/out --jobs 2 --no-plots EXIT 0
             STDOUT "speed, straight pipe \\| mm/s \\| 100 \\| 160" "wide / A" "4 runs"
             STDERR "\\[4/4\\] " "mm/s, slip")
set_tests_properties(cli_reproduce_tiny PROPERTIES FIXTURES_SETUP reproduce_tiny)
add_cli_test(reproduce_failed_run
             CONFIG_YAML "base: {sim: {duration_s: 0.5}}\nruns:\n  - {name: violent, pipes: [straight],\
 controller: {sine: {amplitude_N: 1000, clip_N: 1000, ramp_s: 0}}}"
             ARGS reproduce @CONFIG@ --out @WORK_DIR@/out --no-plots EXIT 3
             STDERR "FAILED, length_limit" "1 of 1 runs failed")
# compare reads what simulate and reproduce wrote: a row per run, a row per entry and pipe.
add_cli_test(compare_runs
             ARGS compare ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/reproduce_tiny/out
                  ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/simulate_run/out --out @WORK_DIR@/out --no-plots
             EXIT 0 STDOUT "\\| A, paper_narrowing \\| reproduce \\| 1 \\| [0-9]+ \\| [0-9.]+ \\|.*\\| no \\|"
             "\\| wide, straight \\| reproduce \\| 1 \\|" "\\| out \\| simulate \\| 1 \\|")
set_tests_properties(cli_compare_runs PROPERTIES FIXTURES_REQUIRED "reproduce_tiny;simulate_run"
                                                 FIXTURES_SETUP compare_runs)
add_cli_test(compare_not_a_result ARGS compare @WORK_DIR@ EXIT 2 STDERR "compare_not_a_result: not a result directory")
if(EXISTS /usr/bin/python3)
  execute_process(COMMAND /usr/bin/python3 -c "import matplotlib, yaml"
                  RESULT_VARIABLE matplotlib_missing OUTPUT_QUIET ERROR_QUIET)
  if(matplotlib_missing EQUAL 0)
    set(tiny_out ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/reproduce_tiny/out)
    add_test(NAME plot_reproduce
             COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_reproduce.py ${tiny_out})
    set_tests_properties(plot_reproduce PROPERTIES FIXTURES_REQUIRED reproduce_tiny
                                                   FIXTURES_SETUP reproduce_plots)
    # md5sum fails on a missing file.
    add_test(NAME plot_reproduce_pngs
             COMMAND ${CMAKE_COMMAND} -E md5sum
                     ${tiny_out}/plots/fig11_force_progress_slip.png
                     ${tiny_out}/plots/fig10_energy_cot.png
                     ${tiny_out}/plots/fig12_kymograph_A.png
                     ${tiny_out}/plots/fig12_kymograph_wide.png
                     ${tiny_out}/plots/table3_spread.png)
    set_tests_properties(plot_reproduce_pngs PROPERTIES FIXTURES_REQUIRED reproduce_plots)
    add_test(NAME plot_compare COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_compare.py
                                       ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/compare_runs/out)
    set_tests_properties(plot_compare PROPERTIES FIXTURES_REQUIRED compare_runs PASS_REGULAR_EXPRESSION "compare.png")
    # One simulate run (the SHC with feedback, so with its activations too).
    set(run_out ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/simulate_run/out)
    add_test(NAME plot_run COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_run.py ${run_out})
    set_tests_properties(plot_run PROPERTIES FIXTURES_REQUIRED simulate_run FIXTURES_SETUP run_plots
                                             PASS_REGULAR_EXPRESSION "energy_cot.png, force_progress.png, kymograph.png, shc.png")
    add_test(NAME plot_run_pngs
             COMMAND ${CMAKE_COMMAND} -E md5sum ${run_out}/plots/kymograph.png ${run_out}/plots/energy_cot.png
                     ${run_out}/plots/force_progress.png ${run_out}/plots/shc.png)
    set_tests_properties(plot_run_pngs PROPERTIES FIXTURES_REQUIRED run_plots)
    # The animation of the same run: a GIF of a frame per 0.1 s; a directory without a run says so.
    add_test(NAME animate_run COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/animate_run.py ${run_out}
                                      --out ${CMAKE_CURRENT_BINARY_DIR}/animate_run/animation.gif)
    set_tests_properties(animate_run PROPERTIES FIXTURES_REQUIRED simulate_run
                         PASS_REGULAR_EXPRESSION "animation in .*animation.gif: [1-9][0-9]* frames")
    add_test(NAME animate_run_not_a_run COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/animate_run.py
                                                ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(animate_run_not_a_run PROPERTIES PASS_REGULAR_EXPRESSION "not a wormtune run")
    add_test(NAME plot_run_not_a_run COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_run.py
                                             ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(plot_run_not_a_run PROPERTIES PASS_REGULAR_EXPRESSION "not a wormtune simulate output")
    # A failed run that stopped in its first tick has a single sample: nothing to draw.
    add_test(NAME plot_run_single_sample COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_run.py
                                                 ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/simulate_failure/out)
    set_tests_properties(plot_run_single_sample PROPERTIES FIXTURES_REQUIRED simulate_failure
                                                           PASS_REGULAR_EXPRESSION "fewer than two samples")
    # The sine (no activations) on a body shorter than segment 6, in a pipe given as a table
    # that narrows.
    add_cli_test(simulate_short_sine
                 CONFIG_YAML "body: {segments: 4}\ncontroller: {sine: {waves: 1}}\nsim: {duration_s: 0.5}\npipe: {table: [[0, 0.038], [0.5, 0.038], [0.6, 0.036], [1.6, 0.036]]}"
                 ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 0 STDOUT "status +ok")
    set_tests_properties(cli_simulate_short_sine PROPERTIES FIXTURES_SETUP simulate_short_sine)
    add_test(NAME plot_run_short_sine COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_run.py
                                              ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/simulate_short_sine/out)
    set_tests_properties(plot_run_short_sine PROPERTIES FIXTURES_REQUIRED simulate_short_sine
                         PASS_REGULAR_EXPRESSION "plots in .*: energy_cot.png, force_progress.png, kymograph.png\n")
    # The README's examples, each at a small scale (tests/readme_commands.py), and that the
    # check fails on an example that does not run and on one that writes outside results/try/.
    set(readme_check /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/readme_commands.py
        --wormtune $<TARGET_FILE:wormtune> --repo ${CMAKE_SOURCE_DIR})
    if(NOT WORMTUNE_PAGMO_BUILT)  # the shipped tune jobs name cmaes
      list(APPEND readme_check --no-pagmo)
    endif()
    add_test(NAME readme_commands COMMAND ${readme_check} --work ${CMAKE_CURRENT_BINARY_DIR}/readme_commands)
    set_tests_properties(readme_commands PROPERTIES PROCESSORS 2 TIMEOUT 300)
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_bad.md
         "```sh\nwormtune simulate configs/paper_sine_straight.yaml --out results/try/a\n"
         "wormtune simulate configs/missing.yaml --out results/try/b\n"
         "wormtune compare results/reproduce --out results/compare\n```\n")
    add_test(NAME readme_commands_finds_failure
             COMMAND ${readme_check} --work ${CMAKE_CURRENT_BINARY_DIR}/readme_bad
                     --readme ${CMAKE_CURRENT_BINARY_DIR}/readme_bad.md)
    set_tests_properties(readme_commands_finds_failure PROPERTIES
                         PASS_REGULAR_EXPRESSION "FAIL \\(exit 2\\): wormtune simulate configs/missing.yaml.*its --out is not under results/try/.*1 of 3 README commands passed")
    # cmake --install into a temporary prefix; the installed CLI draws its plots from there,
    # and examples/custom_metric builds and runs against the installed package. Not in the
    # sanitizer build: its libraries need the sanitizers' runtime, which a user's plain
    # build of the example does not link.
    if(NOT WORMTUNE_SANITIZE)
      add_test(NAME example_against_install
               COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                       -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/example_against_install
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_install_example.cmake)
      set_tests_properties(example_against_install PROPERTIES TIMEOUT 300)
    endif()
    # The tuning plots of a CI job's directory.
    add_test(NAME plot_tune COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_tune.py
                                    ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_ci/out)
    set_tests_properties(plot_tune PROPERTIES FIXTURES_REQUIRED tune_ci
                         PASS_REGULAR_EXPRESSION "plots in .*: convergence.png, parameters.png, pairs.png")
    add_test(NAME plot_tune_draws COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_tune.py
                                          ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_random/out)
    set_tests_properties(plot_tune_draws PROPERTIES FIXTURES_REQUIRED tune_random
                         PASS_REGULAR_EXPRESSION "plots in .*: convergence.png, parameters.png, pairs.png, draws.png")
    # The robust-tuning scripts: robust_claim.py and algorithm_table.py on hand-made
    # directories of known numbers, then heldout.py (the CI job's answer run again on its
    # held-out draws gives its runs to the bit) and both on the CI job's files.
    add_test(NAME robust_scripts_synthetic COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/robust_scripts.py synthetic
                                                   ${CMAKE_CURRENT_BINARY_DIR}/robust_scripts_synthetic)
    set_tests_properties(robust_scripts_synthetic PROPERTIES PASS_REGULAR_EXPRESSION "synthetic .* passed")
    add_test(NAME robust_claim_committed COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/robust_scripts.py committed
                                                 ${CMAKE_CURRENT_BINARY_DIR}/robust_claim_committed)
    set_tests_properties(robust_claim_committed PROPERTIES PASS_REGULAR_EXPRESSION "holds all [0-9]+ rows")
    add_test(NAME robust_scripts_ci COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/robust_scripts.py ci
                                            ${CMAKE_CURRENT_BINARY_DIR}/robust_scripts_ci --wormtune $<TARGET_FILE:wormtune>
                                            --fixture ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_random/out)
    set_tests_properties(robust_scripts_ci PROPERTIES FIXTURES_REQUIRED tune_random
                         PASS_REGULAR_EXPRESSION "on the CI job passed")
  endif()
endif()
# gait: --help, strict jobs, the small CI gait, an Ipopt failure (exit 3, gait.json written).
add_cli_test(gait_help ARGS gait --help EXIT 0
             STDOUT "Exit codes" "gait\\.json" "schedule:" "min_positive_work" "replay/" "--set KEY=VALUE"
             "--out DIR +output directory \\(default: results/gait/<name>\\)")
add_cli_test(gait_set_bad_value ARGS gait ${CMAKE_SOURCE_DIR}/configs/ci/gait_small.yaml --set knots=2 --out @WORK_DIR@/out
             EXIT 2 STDERR "gait_small\\.yaml, --set knots=2: knots: must be in")
add_cli_test(gait_bad_run_time_limit CONFIG_YAML "run_time_limit_s: soon" ARGS gait @CONFIG@ --out @WORK_DIR@/out
             EXIT 2 STDERR "config\\.yaml:1: run_time_limit_s: expected a time in \\(0, 1e9\\] s, got 'soon'")
add_cli_test(gait_unknown_key CONFIG_YAML "knotz: 20" ARGS gait @CONFIG@ --out @WORK_DIR@/out EXIT 2
             STDERR "config\\.yaml:1: knotz: unknown key")
add_cli_test(gait_bad_model CONFIG_YAML "model: {body: {segmnts: 6}}" ARGS gait @CONFIG@ --out @WORK_DIR@/out
             EXIT 2 STDERR "body\\.segmnts")
add_cli_test(gait_bad_range CONFIG_YAML "bounds: {length_max_m: 0.09}" ARGS gait @CONFIG@ --out @WORK_DIR@/out
             EXIT 2 STDERR "config\\.yaml:1: bounds\\.length_max_m: must be in \\(lc, 2 l0\\)")
add_cli_test(gait_min_work_without_speed CONFIG_YAML "objective: min_positive_work" ARGS gait @CONFIG@
             --out @WORK_DIR@/out EXIT 2 STDERR "speed_mps")
add_cli_test(gait_small ARGS gait ${CMAKE_SOURCE_DIR}/configs/ci/gait_small.yaml --out @WORK_DIR@/out --no-plots
             EXIT 0 STDOUT "Solve_Succeeded" "stride 0\\.045[0-9] m \\(bound 0\\.0450\\)" "replay ok")
set_tests_properties(cli_gait_small PROPERTIES FIXTURES_SETUP gait_small)
# Its replay is a playback run: 'wormtune simulate replay/config.resolved.yaml' redoes it bit
# for bit (summary.json, series.csv), from the table and start state written beside it.
add_rerun_test(cli_gait_replay_reruns gait_small gait_small/out/replay gait_replay_rerun)
add_cli_test(simulate_playback_without_table CONFIG_YAML "controller:\n  type: playback\n  playback: {file: absent.csv}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 2
             STDERR "config\\.yaml:3: controller\\.playback\\.file: cannot read '.*absent\\.csv': no such file")
add_cli_test(gait_ipopt_failure
             CONFIG_YAML "model: {body: {segments: 6}}\nschedule: {per_wave: 3}\nknots: 20\nipopt: {max_iterations: 2}"
             ARGS gait @CONFIG@ --out @WORK_DIR@/out --no-plots EXIT 3
             STDOUT "Maximum_Iterations_Exceeded" STDERR "Ipopt did not succeed")
set_tests_properties(cli_gait_ipopt_failure PROPERTIES FIXTURES_SETUP gait_ipopt_failure)
add_test(NAME cli_gait_ipopt_failure_json
         COMMAND ${CMAKE_COMMAND} -E cat ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/gait_ipopt_failure/out/gait.json)
set_tests_properties(cli_gait_ipopt_failure_json PROPERTIES FIXTURES_REQUIRED gait_ipopt_failure
                     PASS_REGULAR_EXPRESSION "\"status\": \"Maximum_Iterations_Exceeded\"")
if(matplotlib_missing EQUAL 0)
  add_test(NAME plot_gait COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_gait.py
                                  ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/gait_small/out)
  set_tests_properties(plot_gait PROPERTIES FIXTURES_REQUIRED gait_small FIXTURES_SETUP gait_plots
                                            PASS_REGULAR_EXPRESSION "plots in")
  add_test(NAME plot_gait_pngs COMMAND ${CMAKE_COMMAND} -E md5sum
                                       ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/gait_small/out/plots/gait.png
                                       ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/gait_small/out/plots/schedule.png)
  set_tests_properties(plot_gait_pngs PROPERTIES FIXTURES_REQUIRED gait_plots)
endif()
# bench: the table columns that stay meaningful when the machine's speed drifts (the
# paper case always runs its whole trial, about a tenth of a second).
# (Its pipe-validation table at 30 and 60 narrowings: the default 1000-10000 take seconds.)
add_cli_test(bench_small ARGS bench --repeats 1 --sizes 6 --duration 0.05 --narrowings 30 60 --skip-reproduction
             --skip-objective EXIT 0
             STDOUT "paper setup: 12 segments" "\n +30 +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+\n +60 +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+ +[0-9.]+\n" "Newton iterations and [0-9.]+ active-set passes per step"
             "newton/step +passes/step" " 6 +50 " "sine fit .*10000 samples.*ms wall, [0-9.]+ ms CPU .*A = 70\\.[01]")
# --set reaches every case: a 4 ms period takes a quarter of the paper trial's 1 ms steps
# (9.5 s until the head leaves the pipe), and the scaling case 0.05 s / 4 ms = 13 steps.
add_cli_test(bench_set ARGS bench --repeats 1 --sizes 6 --duration 0.05 --narrowings 10 --skip-reproduction --skip-objective
             --set sim.control_dt_s=0.004 --set sim.dt_max_s=0.004 --set sim.event_dt_s=0.004 EXIT 0
             STDOUT "every case with --set sim\\.control_dt_s=0\\.004" " 2[2-4][0-9][0-9] steps"
             " 6 +13 ")
add_cli_test(bench_set_unknown_key ARGS bench --skip-reproduction --set sim.dt_maxx=1 EXIT 2
             STDERR "sim\\.dt_maxx" "did you mean 'sim\\.dt_max_s'")

# fit-sine: controller A's own run fitted back to eq. 6 (the fit, the wave, the loop), then
# the run directory it wrote fitted from its series.csv, and fitted_sine.yaml simulated;
# each bad input with its named error and exit 2.
add_cli_test(fit_sine_help ARGS fit-sine --help EXIT 0
             STDOUT "min\\(c, A sin\\(2 pi f t \\+ phi\\) \\+ b\\)" "exactly" "run directory" "from the tail"
                    "--window" "--seeds" "--all-segments" "--loss" "--jobs" "not rerun" "fit\\.json" "fitted_sine\\.yaml" "loop\\.md"
                    "Exit codes")
add_cli_test(fit_sine_sine_run CONFIG_YAML "sim: {duration_s: 8}"
             ARGS fit-sine @CONFIG@ --no-plots --quiet --all-segments --keep-series --out @WORK_DIR@/out EXIT 0
             STDOUT "A +70\\.000 ± 0\\.000 N" "b +7\\.500 ± 0\\.000 N" "c +50\\.000 ± 0\\.000 N"
                    "f +0\\.95000 ± 0\\.00000 Hz" "waves 2\\.000 .*toward the tail" "R\\^2 1\\.00000"
                    "\n +12 +70\\.000 +7\\.500 +50\\.000")
set_tests_properties(cli_fit_sine_sine_run PROPERTIES FIXTURES_SETUP fit_sine_run)
set(fit_out ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/fit_sine_sine_run/out)
add_cli_test(fit_sine_run_directory ARGS fit-sine ${fit_out}/runs/source_straight_seed1 --no-plots --no-loop
             --out @WORK_DIR@/out EXIT 0 STDOUT "A +70\\.000" "c +50\\.000" "samples")
add_cli_test(fit_sine_fitted_yaml_runs ARGS simulate ${fit_out}/fitted_sine.yaml --quiet --out @WORK_DIR@/out
             EXIT 0 STDOUT "status +ok")
add_test(NAME cli_fit_sine_loop_md COMMAND ${CMAKE_COMMAND} -E cat ${fit_out}/loop.md)
set_tests_properties(cli_fit_sine_run_directory cli_fit_sine_fitted_yaml_runs cli_fit_sine_loop_md
                     PROPERTIES FIXTURES_REQUIRED fit_sine_run)
# The source is controller A itself: the fitted sine is the same controller, run for run.
set_tests_properties(cli_fit_sine_loop_md PROPERTIES PASS_REGULAR_EXPRESSION
                     "speed after the ramp \\| mm/s \\| 160\\.0 \\(n=1\\) \\| 160\\.0 \\(n=1\\).*slip loss over the run \\| J \\| 1\\.3 \\(n=1\\) \\| 1\\.3 \\(n=1\\)")
# An interrupted fit-sine resumes: the runs done are skipped, the fit is the same bytes.
add_test(NAME cli_fit_sine_resumes
         COMMAND ${CMAKE_COMMAND} -DWORMTUNE=$<TARGET_FILE:wormtune>
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli_tests/fit_sine_resumes
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_fit_resume.cmake)
add_cli_test(fit_sine_not_a_run ARGS fit-sine @WORK_DIR@ --no-plots EXIT 2
             STDERR "error \\(not_a_run\\): .* is not a run directory")
add_cli_test(fit_sine_constant_force CONFIG_YAML "controller: {sine: {amplitude_N: 0}}\nsim: {duration_s: 5}"
             ARGS fit-sine @CONFIG@ --no-plots --quiet --out @WORK_DIR@/out EXIT 2 STDERR "error \\(constant_force\\)")
add_cli_test(fit_sine_short_window CONFIG_YAML "sim: {duration_s: 6}"
             ARGS fit-sine @CONFIG@ --no-plots --quiet --window 3 4.5 --out @WORK_DIR@/out EXIT 2
             STDERR "error \\(short_window\\): segment 6, seed 1: the window \\[3, 4\\.5\\] s holds fewer than two periods")
add_cli_test(fit_sine_bad_segment CONFIG_YAML "sim: {duration_s: 6}"
             ARGS fit-sine @CONFIG@ --no-plots --quiet --segment 13 --out @WORK_DIR@/out EXIT 2
             STDERR "^error \\(bad_option\\): segment 13 is not one of the body's 1\\.\\.12")
# ... checked before anything runs: no progress line comes first, even without --quiet.
add_cli_test(fit_sine_bad_segment_first CONFIG_YAML "sim: {duration_s: 6}"
             ARGS fit-sine @CONFIG@ --no-plots --segment 13 --out @WORK_DIR@/out EXIT 2
             STDERR "^error \\(bad_option\\): segment 13 is not one")
add_cli_test(fit_sine_bad_set CONFIG_YAML "seed: 2"
             ARGS fit-sine @CONFIG@ --no-plots --set controller.sine.clip=3 --out @WORK_DIR@/out EXIT 2
             STDERR "controller\\.sine\\.clip")
add_cli_test(fit_sine_bad_window CONFIG_YAML "seed: 2"
             ARGS fit-sine @CONFIG@ --no-plots --window 5 4 --out @WORK_DIR@/out EXIT 2 STDERR "T0 must be below T1")
if(DEFINED matplotlib_missing AND matplotlib_missing EQUAL 0)
  add_test(NAME plot_fit COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_fit.py ${fit_out})
  set_tests_properties(plot_fit PROPERTIES FIXTURES_REQUIRED fit_sine_run FIXTURES_SETUP fit_plot
                                           PASS_REGULAR_EXPRESSION "plot in .*: fit\\.png")
  add_test(NAME plot_fit_png COMMAND ${CMAKE_COMMAND} -E md5sum ${fit_out}/fit.png)
  set_tests_properties(plot_fit_png PROPERTIES FIXTURES_REQUIRED fit_plot)
  add_test(NAME plot_fit_not_a_fit COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/scripts/plot_fit.py ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(plot_fit_not_a_fit PROPERTIES PASS_REGULAR_EXPRESSION "not a wormtune fit-sine output")
endif()
# tune: help, a CI job's files and plots, a bad job, a changed job against an old
# directory, and an interrupted (SIGTERM) and a killed (SIGKILL) job resuming to the same
# tune.json.
# Progress lines name why a point that ran misses the constraints, and why a failure failed.
add_cli_test(tune_progress_says_infeasible
             ARGS tune ${PROJECT_SOURCE_DIR}/configs/ci/tune_shc.yaml --no-plots --out @WORK_DIR@/out
                  --set stop.evaluations=2 --set constraints.min_speed_mps=0.2
             EXIT 0 STDERR "\\[1/3\\] start: [0-9.]+ \\(infeasible: mean speed 0\\.[0-9]+ m/s < min_speed_mps 0\\.2\\)  best [0-9.]+ \\(none feasible yet\\)")
add_cli_test(tune_progress_says_why_failed
             ARGS tune ${PROJECT_SOURCE_DIR}/configs/ci/tune_shc.yaml --no-plots --out @WORK_DIR@/out
                  --set stop.evaluations=1 --set base.sim.duration_s=0.3
             EXIT 3 STDERR "\\[1/2\\] start: [0-9.e+]+ \\(failed: base seed 1: [a-z]")
add_cli_test(tune_help ARGS tune --help EXIT 0
             STDOUT "parameters: +\\[required\\]" "objective: +\\[required\\]" "algorithm: +\\[required\\]"
                    "slip_loss_per_m" "actuator_positive_work_per_m" "GN_MLSL_LDS" "AUGLAG" "evaluations\\.csv" "130"
                    "--out DIR +output directory \\(default: results/tune/<job name>\\)")
add_cli_test(tune_ci ARGS tune ${PROJECT_SOURCE_DIR}/configs/ci/tune_sine.yaml --quiet --out @WORK_DIR@/out
             --set stop.evaluations=10 EXIT 0
             STDOUT "finished after 11 evaluations" "GN_DIRECT_L inside AUGLAG" "best: ")
set_tests_properties(cli_tune_ci PROPERTIES FIXTURES_SETUP tune_ci)
add_test(NAME cli_tune_ci_best_config_runs
         COMMAND wormtune simulate ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_ci/out/best_config.yaml --quiet
                 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_ci/best_run)
set_tests_properties(cli_tune_ci_best_config_runs PROPERTIES FIXTURES_REQUIRED tune_ci PASS_REGULAR_EXPRESSION "status +ok")
add_test(NAME cli_tune_ci_best_plan_runs
         COMMAND wormtune reproduce ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_ci/out/best_plan.yaml --quiet --no-plots
                 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_ci/best_plan)
set_tests_properties(cli_tune_ci_best_plan_runs PROPERTIES FIXTURES_REQUIRED tune_ci PASS_REGULAR_EXPRESSION "runs in")
# A robust CI job: a random: scenario (its draws written as configs simulate runs), CVaR over
# the runs and a pass rate.
add_cli_test(tune_random ARGS tune ${PROJECT_SOURCE_DIR}/configs/ci/tune_random.yaml --quiet --no-plots
             --out @WORK_DIR@/out EXIT 0
             STDOUT "finished after 17 evaluations" "best: .*\\(ok\\)" "fresh_seeds: best")
set_tests_properties(cli_tune_random PROPERTIES FIXTURES_SETUP tune_random)
add_test(NAME cli_tune_random_draw_runs
         COMMAND wormtune simulate ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_random/out/draws/drawn_seed3.yaml --quiet
                 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_random/draw_run)
set_tests_properties(cli_tune_random_draw_runs PROPERTIES FIXTURES_REQUIRED tune_random PASS_REGULAR_EXPRESSION "status +ok")
add_test(NAME cli_tune_random_heldout_draw_runs
         COMMAND wormtune simulate ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_random/out/draws/fresh_seeds/drawn_seed12.yaml
                 --quiet --out ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_random/heldout_draw_run)
set_tests_properties(cli_tune_random_heldout_draw_runs PROPERTIES FIXTURES_REQUIRED tune_random PASS_REGULAR_EXPRESSION "status +ok")
add_cli_test(tune_bad_parameter CONFIG_YAML "objective: speed\nalgorithm: {name: LN_SBPLX}\nparameters:\n  - {key: controller.sine.amplitud_N, lower: 1, upper: 2}"
             ARGS tune @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 2
             STDERR "config\\.yaml:4: parameters\\[0\\]\\.key" "amplitud_N")
add_cli_test(tune_changed_job ARGS tune ${PROJECT_SOURCE_DIR}/configs/ci/tune_sine.yaml --quiet --no-plots
             --out ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_ci/out --set stop.evaluations=10 --set objective=speed EXIT 2
             STDERR "holds a tuning of another job \\(changed: objective\\.terms\\[0\\]\\.metric")
set_tests_properties(cli_tune_changed_job PROPERTIES FIXTURES_REQUIRED tune_ci)
add_test(NAME cli_tune_interrupted_resumes
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_tune_resume.sh $<TARGET_FILE:wormtune>
                 ${PROJECT_SOURCE_DIR}/configs/ci/tune_shc.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_resume)
set_tests_properties(cli_tune_interrupted_resumes PROPERTIES PASS_REGULAR_EXPRESSION "resumed to the same tune.json")
# SIGINT and SIGTERM: every job kind stops cleanly and resumes to the uninterrupted result;
# on glibc, a SIGTERM from a shared library's constructor too (before main: cli/main.cc
# catches it from .preinit_array under the same test, which another C library does not run).
include(CheckCXXSymbolExists)
check_cxx_symbol_exists(__GLIBC__ "cstdlib" WORMTUNE_GLIBC)
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND WORMTUNE_GLIBC)
  add_library(raise_sigterm MODULE raise_sigterm.cc)
  set(raise_sigterm_lib $<TARGET_FILE:raise_sigterm>)
endif()
add_test(NAME cli_interrupted_jobs_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_interrupts.sh $<TARGET_FILE:wormtune>
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/interrupted_jobs ${raise_sigterm_lib})
set_tests_properties(cli_interrupted_jobs_resume PROPERTIES PASS_REGULAR_EXPRESSION "every job kind stopped cleanly")
# A test script run as SCRIPT WORMTUNE SOURCE_DIR WORK_DIR that passes when it prints PASS.
function(add_script_test name script work pass)
  add_test(NAME ${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${script} $<TARGET_FILE:wormtune> ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/${work})
  set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${pass}")
endfunction()
# A tuning whose evaluations.csv, robustness log or whole --out, or a reproduce whose --out, is
# deleted while it runs stops naming it.
add_script_test(cli_tune_deleted_log expect_deleted_log.sh tune_deleted_log "stopped naming it")
# A tuning's or a reproduce's --out moved (mv) while it runs stops naming where it went; the
# tuning resumes there. (Without the check the tuning ran on for minutes: the timeout fails it.)
add_script_test(cli_moved_out expect_moved_out.sh moved_out "stopped naming where it went")
set_tests_properties(cli_moved_out PROPERTIES TIMEOUT 120)  # 30 s under ASan on a busy machine
# Inputs that are not regular files (directories, FIFOs, devices) are refused at once.
add_script_test(cli_inputs_not_regular_files expect_not_regular.sh inputs_not_regular
                "every input that is not a regular file")
set_tests_properties(cli_inputs_not_regular_files PROPERTIES TIMEOUT 60)  # a FIFO read blocks
# A locked output directory: every job kind refuses it while a tuning runs there.
add_script_test(cli_output_dir_locked expect_locked.sh output_dir_locked "every job kind refused")
# pagmo2 CMA-ES over a random: scenario in whole generations, stopped and resumed (run on
# 1 thread, resumed on 2: the same tune.json); without pagmo its name says so (exit 2).
if(WORMTUNE_PAGMO_BUILT)
  add_test(NAME cli_tune_cmaes_resumes
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_tune_resume.sh $<TARGET_FILE:wormtune>
                   ${PROJECT_SOURCE_DIR}/configs/ci/tune_cmaes.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/tune_cmaes_resume)
  set_tests_properties(cli_tune_cmaes_resumes PROPERTIES PASS_REGULAR_EXPRESSION "resumed to the same tune.json")
else()
  add_cli_test(tune_cmaes_not_built ARGS tune ${PROJECT_SOURCE_DIR}/configs/ci/tune_cmaes.yaml --quiet --out @WORK_DIR@/out
               EXIT 2 STDERR "algorithm\\.name: cmaes is a pagmo2 algorithm, and this build has no pagmo")
endif()
# bench times a robust job's whole-generation batches (a random: scenario) the same way.
add_cli_test(bench_objective_batch ARGS bench --repeats 1 --sizes 6 --duration 0.05 --narrowings 10 --skip-reproduction --batch 3
             --objective-job ${PROJECT_SOURCE_DIR}/configs/ci/tune_random.yaml EXIT 0
             STDOUT "objective: .*tune_random\\.yaml at its start and 2 more points, 4 runs per evaluation, whole batches of 3 evaluations"
             "objective, 2 threads .*evaluations/s, .*x of 1 thread")
# bench times a tuning job's objective on 1 and 2 threads against bare simulate calls.
add_cli_test(bench_objective ARGS bench --repeats 1 --sizes 6 --duration 0.05 --narrowings 10 --skip-reproduction
             --objective-job ${PROJECT_SOURCE_DIR}/configs/ci/tune_shc.yaml EXIT 0
             STDOUT "objective: .*tune_shc\\.yaml at its start, 2 runs per evaluation"
             "objective, 1 thread .* evaluations/s .cpu [0-9.]+ s., layer overhead -?[0-9.]+% wall, -?[0-9.]+% cpu" "objective, 2 threads .*x of 1 thread")

# Controller D: a bad gain or a gait of another segment count is exit 2, naming the key.
set(paper_gait ${PROJECT_SOURCE_DIR}/results/gait/paper_095Hz/gait.csv)
add_cli_test(simulate_gait_follower_bad_gain
             CONFIG_YAML "controller:\n  type: gait_follower\n  gait_follower: {file: ${paper_gait}, friction_margin: 1.5}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 2
             STDERR "config\\.yaml:3: controller\\.gait_follower\\.friction_margin: .*in \\(0, 1\\]")
add_cli_test(simulate_gait_follower_other_segment_count
             CONFIG_YAML "body: {segments: 6}\ncontroller:\n  type: gait_follower\n  gait_follower: {file: ${paper_gait}}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 2
             STDERR "controller\\.gait_follower\\.file: is a gait of 12 segments, but body\\.segments = 6")
# A D run keeps its gait beside its config: 'wormtune simulate out/config.resolved.yaml' from
# another directory is the same run, bit for bit, from that copy.
add_cli_test(simulate_gait_follower_run
             CONFIG_YAML "controller:\n  type: gait_follower\n  gait_follower: {file: ${paper_gait}}\nsim: {duration_s: 0.5}"
             ARGS simulate @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 0 STDOUT "status +ok")
set_tests_properties(cli_simulate_gait_follower_run PROPERTIES FIXTURES_SETUP gait_follower_run)
add_rerun_test(cli_gait_follower_rerun_is_the_same_run gait_follower_run simulate_gait_follower_run/out gait_follower_rerun)
# The default reproduction (the paper's plan, 20 seeds) gives the committed comparison, bit
# for bit. Not under the sanitizers (the whole plan takes a minute there);
# Reproduce.DefaultPlanGivesEveryQuantityForEveryController runs 2 of its seeds in both.
if(NOT WORMTUNE_SANITIZE)
  add_test(NAME cli_reproduce_matches_committed
           COMMAND sh -c "rm -rf \"$2\" && \"$1\" reproduce --out \"$2\" --no-plots --quiet > /dev/null && cmp \"$2/comparison.json\" \"$3\" && echo the committed comparison, bit for bit"
                   sh $<TARGET_FILE:wormtune> ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/reproduce_committed
                   ${PROJECT_SOURCE_DIR}/results/reproduce/comparison.json)
  set_tests_properties(cli_reproduce_matches_committed PROPERTIES PROCESSORS 2
                       PASS_REGULAR_EXPRESSION "the committed comparison, bit for bit")
endif()
# Shards: a small plan (6 runs) in two shards, then the unsharded command, is the whole plan.
set(small_plan ${CMAKE_CURRENT_BINARY_DIR}/small_plan.yaml)
file(WRITE ${small_plan}
     "base:\n  body: {segments: 8, start_m: 0.1}\n  sim: {duration_s: 1.5}\nseeds: [1, 2, 3]\nstart_offset_m: 1e-7\n\
runs:\n  - {name: A, paper: A, pipes: &short [{name: short, preset: straight, length_m: 0.6}]}\n\
  - {name: C, paper: C, controller: {type: shc_feedback}, pipes: *short}\n")
add_test(NAME cli_reproduce_shards_merge
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_shards_merge.sh $<TARGET_FILE:wormtune>
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/shards ${small_plan})
set_tests_properties(cli_reproduce_shards_merge PROPERTIES
                     PASS_REGULAR_EXPRESSION "two shards and the merge: the whole plan's outputs \\(6 runs\\)")
add_cli_test(reproduce_bad_shard ARGS reproduce --shard 3/2 --out @WORK_DIR@/out EXIT 2 STDERR "--shard" "I/N")

# sweep: help, a bad design, a search key, two shards and the merge against the whole sweep.
set(sweep_ci ${PROJECT_SOURCE_DIR}/configs/ci/sweep_small.yaml)
add_cli_test(sweep_help ARGS sweep --help EXIT 0 STDOUT "lhs" "sobol" "--shard" "sweep\\.csv" "Exit codes")
add_cli_test(sweep_bad_design CONFIG_YAML "objective: speed\nparameters:\n  - {key: controller.sine.amplitude_N, lower: 40, upper: 100}\n\
design: {kind: grid, levels: [3, 2]}"
             ARGS sweep @CONFIG@ --out @WORK_DIR@/out EXIT 2 STDERR "config\\.yaml:4: design\\.levels" "one count per parameter")
add_cli_test(sweep_search_key CONFIG_YAML "parameters:\n  - {key: controller.sine.amplitude_N, lower: 40, upper: 100}\n\
design: {kind: lhs, points: 4}\nstop: {evaluations: 5}"
             ARGS sweep @CONFIG@ --out @WORK_DIR@/out EXIT 2 STDERR "config\\.yaml:4: stop" "tuning job's key")
add_cli_test(sweep_bad_kind CONFIG_YAML "objective: speed\nparameters:\n  - {key: controller.sine.amplitude_N, lower: 40, upper: 100}\n\
design: {kind: halton, points: 4}"
             ARGS sweep @CONFIG@ --out @WORK_DIR@/out EXIT 2 STDERR "config\\.yaml:4: design\\.kind" "grid, lhs or sobol")
# An integer key: a grid's levels must fall on integers, a Latin hypercube is refused, and a
# tuning job says its parameters are real-valued (all exit 2, naming the key).
add_cli_test(sweep_integer_levels CONFIG_YAML "objective: speed\nparameters:\n  - {key: body.segments, lower: 6, upper: 12}\n\
design: {kind: grid, levels: 5}"
             ARGS sweep @CONFIG@ --out @WORK_DIR@/out EXIT 2
             STDERR "config\\.yaml:4: design\\.levels: body\\.segments is an integer: 5 levels over \\[6, 12\\] put level 2 at 7\\.5" "dividing 6: 2, 3, 4, 7")
# The same error from a --set names the --set, not the file's line of the value it replaced.
add_cli_test(sweep_integer_levels_set CONFIG_YAML "objective: speed\nparameters:\n  - {key: body.segments, lower: 6, upper: 12}\n\
design: {kind: grid, levels: 3}"
             ARGS sweep @CONFIG@ --set design.levels=5 --out @WORK_DIR@/out EXIT 2
             STDERR "config\\.yaml, --set design\\.levels=5: design\\.levels: body\\.segments is an integer: 5 levels")
add_cli_test(sweep_integer_lhs CONFIG_YAML "objective: speed\nparameters:\n  - {key: body.segments, lower: 6, upper: 12}\n\
design: {kind: lhs, points: 4}"
             ARGS sweep @CONFIG@ --out @WORK_DIR@/out EXIT 2
             STDERR "config\\.yaml:4: design\\.kind: a Latin hypercube needs real-valued keys. body\\.segments is an integer")
add_cli_test(tune_integer_key CONFIG_YAML "objective: speed\nalgorithm: {name: LN_BOBYQA}\nparameters:\n\
  - {key: controller.shc.waves, lower: 1, upper: 3}"
             ARGS tune @CONFIG@ --out @WORK_DIR@/out EXIT 2
             STDERR "config\\.yaml:4: parameters\\[0\\]\\.key: a tuning parameter must be real-valued. controller\\.shc\\.waves is an integer")
# The sweep draws its plots itself (the plot script found beside the build or the install).
if(DEFINED matplotlib_missing AND matplotlib_missing EQUAL 0)
  add_cli_test(sweep_plots ARGS sweep ${sweep_ci} --quiet --jobs 2 --out @WORK_DIR@/out EXIT 0
               STDOUT "plots in .*out/plots: map_objective\\.png, " "2 of 6 points marked x")
  # One key (an integer one): curves.png, the 4-segment worm's stall marked x; three keys:
  # scatter_matrix.png, every failed point marked x.
  set(sweep_worm "base:\n  body: {segments: 6}\n  pipe: {length_m: 0.6}\n  controller: {type: sine, sine: {ramp_s: 0.5}}\n\
  sim: {duration_s: 2.0}\nobjective: slip_loss_per_m\nparameters:\n")
  add_cli_test(sweep_plots_curves CONFIG_YAML "${sweep_worm}  - {key: body.segments, lower: 4, upper: 8}\n\
design: {kind: grid, levels: 3}"
               ARGS sweep @CONFIG@ --quiet --out @WORK_DIR@/out EXIT 0
               STDOUT "plots in .*out/plots: curves\\.png. 1 of 3 points marked x \\(failed\\)")
  add_cli_test(sweep_plots_scatter_matrix CONFIG_YAML "${sweep_worm}  - {key: controller.sine.amplitude_N, lower: 40, upper: 100}\n\
  - {key: controller.sine.frequency_Hz, lower: 0.6, upper: 1.5, scale: log}\n  - {key: body.segments, lower: 4, upper: 8}\n\
design: {kind: grid, levels: 2}"
               ARGS sweep @CONFIG@ --quiet --jobs 2 --out @WORK_DIR@/out EXIT 0
               STDOUT "plots in .*out/plots: scatter_matrix\\.png. 6 of 8 points marked x \\(failed\\)")
endif()
add_test(NAME cli_sweep_shards_merge
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_sweep_shards.sh $<TARGET_FILE:wormtune>
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/sweep_shards ${sweep_ci})
set_tests_properties(cli_sweep_shards_merge PROPERTIES
                     PASS_REGULAR_EXPRESSION "two shards and the merge: the whole sweep's outputs \\(6 points\\)")
# compare lists a sweep's best points (--sweep-best), a row per scenario.
add_cli_test(compare_sweep
             ARGS compare ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/sweep_shards/whole --sweep-best 2 --out @WORK_DIR@/out
                  --no-plots
             EXIT 0 STDOUT "\\| whole point [0-9] \\(amplitude_N=[0-9.]+, frequency_Hz=[0-9.]+\\), base \\| sweep \\| 2 \\|")
set_tests_properties(cli_sweep_shards_merge PROPERTIES FIXTURES_SETUP sweep_shards)
set_tests_properties(cli_compare_sweep PROPERTIES FIXTURES_REQUIRED sweep_shards)
# scripts/slurm/sweep_shards.sbatch as a job array of two tasks, then the merge it names.
add_test(NAME cli_slurm_sweep_shards
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_slurm_sweep.sh $<TARGET_FILE:wormtune> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/slurm_sweep ${sweep_ci}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/sweep_shards/whole)
set_tests_properties(cli_slurm_sweep_shards PROPERTIES FIXTURES_REQUIRED sweep_shards
                     PASS_REGULAR_EXPRESSION "the Slurm array's two shards and its merge: the whole sweep's outputs")

# scripts/slurm/tune_seeds.sbatch as two array tasks: runs/tune/NAME_seedK by default.
add_test(NAME cli_slurm_tune_seeds
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_slurm_tune_seeds.sh $<TARGET_FILE:wormtune> ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/slurm_tune_seeds)
set_tests_properties(cli_slurm_tune_seeds PROPERTIES PASS_REGULAR_EXPRESSION "the Slurm array's seed tasks")

# MPI: mpirun -np 2 and -np 3 give the one process's outputs, bit for bit, for a small plan
# (reproduce), a tuning job (NLopt, and CMA-ES where pagmo is built), a sweep, a gait and a sine fit; a killed worker's job resumes. CI runs as root, which Open MPI refuses unless told;
# the box may have fewer cores than ranks.
if(MPI_CXX_FOUND)
  set(mpi_env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
  if(WORMTUNE_SANITIZE)
    # Open MPI 4.1 keeps memory until exit, in plugins whose stacks LeakSanitizer cannot
    # unwind; the runner's code these tests run is leak-checked by the threaded tests.
    list(APPEND mpi_env ASAN_OPTIONS=detect_leaks=0:check_initialization_order=1:strict_init_order=1)
  endif()
  add_test(NAME cli_mpi_reproduce_same
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_same.sh $<TARGET_FILE:wormtune> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_reproduce reproduce ${small_plan}
                   --jobs 1 --quiet --no-plots)
  add_test(NAME cli_mpi_tune_same
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_same.sh $<TARGET_FILE:wormtune> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_tune tune ${PROJECT_SOURCE_DIR}/configs/ci/tune_sine.yaml
                   --set stop.evaluations=6 --jobs 1 --quiet --no-plots)
  add_test(NAME cli_mpi_sweep_same
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_same.sh $<TARGET_FILE:wormtune> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_sweep sweep ${sweep_ci} --jobs 1 --quiet --no-plots)
  # gait: its replay and controller A's cycle go to the pool, one at a time, so to rank 1
  # (rank 0's threads start once every other rank has a batch), whose records cross MPI;
  # the Ipopt solve stays on rank 0.
  add_test(NAME cli_mpi_gait_same
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_same.sh $<TARGET_FILE:wormtune> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_gait_same gait ${PROJECT_SOURCE_DIR}/configs/ci/gait_small.yaml
                   --quiet --no-plots)
  # fit-sine: controller C's source runs over two seeds and the fitted sine's loop go to the
  # pool (file-writing runs: the fit reads their series.csv), the fit stays on rank 0; the
  # fit must succeed (exit 0), not fail alike everywhere.
  set(fit_sine_small ${CMAKE_CURRENT_BINARY_DIR}/fit_sine_small.yaml)
  file(WRITE ${fit_sine_small} "controller: {type: shc_feedback}\nsim: {duration_s: 10}\n")
  add_test(NAME cli_mpi_fit_sine_same
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_same.sh $<TARGET_FILE:wormtune> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_fit_sine_same fit-sine ${fit_sine_small}
                   --seeds 2 --jobs 1 --quiet --no-plots)
  set(mpi_same cli_mpi_reproduce_same cli_mpi_tune_same cli_mpi_sweep_same cli_mpi_gait_same cli_mpi_fit_sine_same)
  # The population path: pagmo2 CMA-ES hands whole generations (7 points x 4 runs) and the
  # robustness check's batch to the pool.
  if(WORMTUNE_PAGMO_BUILT)
    add_test(NAME cli_mpi_tune_cmaes_same
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_same.sh $<TARGET_FILE:wormtune> ${MPIEXEC_EXECUTABLE}
                     ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_tune_cmaes tune ${PROJECT_SOURCE_DIR}/configs/ci/tune_cmaes.yaml
                     --set stop.evaluations=21 --jobs 1 --quiet --no-plots)
    list(APPEND mpi_same cli_mpi_tune_cmaes_same)
  endif()
  set_tests_properties(${mpi_same} PROPERTIES
                       ENVIRONMENT "${mpi_env}" PROCESSORS 2
                       PASS_REGULAR_EXPRESSION "mpirun -np 2 and -np 3: the one process's outputs")
  set_tests_properties(cli_mpi_fit_sine_same PROPERTIES
                       PASS_REGULAR_EXPRESSION "mpirun -np 2 and -np 3: the one process's outputs \\(exit 0\\)")
  # The longest run time limit (1e9 s) on a worker's chunk of 13 runs: rounds x limit once
  # overflowed the clock and ended the job at once ("returned none ... within 0 s").
  set(tiny_plan ${CMAKE_CURRENT_BINARY_DIR}/tiny_plan.yaml)
  file(WRITE ${tiny_plan} "base:\n  sim: {duration_s: 0.2}\nruns:\n  - {name: C, paper: C, controller: {type: shc_feedback}}\n")
  # (its --out emptied first: runs done before would be skipped and test nothing)
  add_test(NAME cli_mpi_longest_run_time_limit
           COMMAND sh -c "rm -rf \"$1\" && shift && exec \"$@\"" sh ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_longest_limit
                   ${MPIEXEC_EXECUTABLE} -np 2 $<TARGET_FILE:wormtune> --run-time-limit 1e9 reproduce ${tiny_plan}
                   --seeds 25 --out ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_longest_limit --no-plots)
  set_tests_properties(cli_mpi_longest_run_time_limit PROPERTIES ENVIRONMENT "${mpi_env}" PROCESSORS 2
                       PASS_REGULAR_EXPRESSION "50 runs in")
  # The run time limit of a plan and of a gait job, --run-time-limit over them, and a run on
  # rank 0's own thread past it.
  add_test(NAME cli_mpi_job_run_time_limits
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_job_limits.sh $<TARGET_FILE:wormtune> ${MPIEXEC_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_job_limits)
  set_tests_properties(cli_mpi_job_run_time_limits PROPERTIES ENVIRONMENT "${mpi_env}" PROCESSORS 2
                       PASS_REGULAR_EXPRESSION "plan and gait run time limits: honoured")
  # A worker killed mid-job: rank 0 names it and its run, and the rerun resumes.
  add_test(NAME cli_mpi_killed_worker_resumes
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_fault.sh $<TARGET_FILE:wormtune> ${MPIEXEC_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR}/configs/ci/tune_shc.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_fault
                   --set stop.evaluations=20 --set base.sim.duration_s=2)
  set_tests_properties(cli_mpi_killed_worker_resumes PROPERTIES ENVIRONMENT "${mpi_env}" PROCESSORS 2
                       PASS_REGULAR_EXPRESSION "the killed worker's job resumed to the same tune.json")
  # SIGINT to mpirun, SIGTERM to every rank, SIGTERM to rank 0: each ends the job as a
  # threaded one ends (the message, exit 130, finished results kept) and the rerun resumes.
  add_test(NAME cli_mpi_interrupted_jobs_resume
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_interrupts.sh $<TARGET_FILE:wormtune> ${MPIEXEC_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_interrupts)
  set_tests_properties(cli_mpi_interrupted_jobs_resume PROPERTIES ENVIRONMENT "${mpi_env}" PROCESSORS 2
                       PASS_REGULAR_EXPRESSION "mpirun jobs stopped cleanly at a signal")
  # Controller D's gait file read on each rank: one that holds another gait, or none, is refused.
  add_test(NAME cli_mpi_gait_checked
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/expect_mpi_gait.sh $<TARGET_FILE:wormtune> ${MPIEXEC_EXECUTABLE}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli_tests/mpi_gait)
  set_tests_properties(cli_mpi_gait_checked PROPERTIES ENVIRONMENT "${mpi_env}" PROCESSORS 2
                       PASS_REGULAR_EXPRESSION "a rank with another gait file was refused")
endif()
# The run time limit and compare's --sweep-best keep to their ranges (NaN and -1 once passed).
add_cli_test(run_time_limit_nan ARGS --run-time-limit nan simulate ${PROJECT_SOURCE_DIR}/configs/paper_sine_straight.yaml
             --out @WORK_DIR@/out EXIT 2 STDERR "--run-time-limit: must be a number of seconds in \\(0, 1e9\\]")
add_cli_test(compare_sweep_best_negative ARGS compare ${PROJECT_SOURCE_DIR}/results/sweep/shc_gamma_zeta --sweep-best -1
             --out @WORK_DIR@/out EXIT 2 STDERR "--sweep-best: Value -1 not in range")
