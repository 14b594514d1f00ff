# Installs the build into WORK_DIR/prefix, checks the installed layout, runs the installed
# CLI away from the source tree (its plot scripts must come from the install), and builds
# and runs examples/custom_metric against the installed CMake package.
# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -P expect_install_example.cmake
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run_or_fail what)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
  set(err "${err}" PARENT_SCOPE)
endfunction()

run_or_fail("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/wormtune lib/libwormtune_core.a lib/libwormtune_optim.a include/wormtune/simulate.h
          include/io/results.h include/optim/run/runner.h lib/cmake/wormtune/wormtuneConfig.cmake
          share/wormtune/scripts/plot_compare.py share/wormtune/configs/paper_sine_straight.yaml)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "the install lacks ${f}")
  endif()
endforeach()

# The installed CLI, run from WORK_DIR: a run, then compare with its plot.
set(config ${prefix}/share/wormtune/configs/paper_sine_straight.yaml)
run_or_fail("installed simulate" ${prefix}/bin/wormtune simulate ${config} --set sim.duration_s=0.3
            --quiet --out run)
run_or_fail("installed compare" ${prefix}/bin/wormtune compare run --out cmp)
if(err MATCHES "no plots" OR NOT EXISTS ${WORK_DIR}/cmp/compare.png)
  message(FATAL_ERROR "the installed compare drew no plot:\n${err}")
endif()

# A project of a user's own against the package.
run_or_fail("configuring the example" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/custom_metric
            -B ${WORK_DIR}/example -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run_or_fail("building the example" ${CMAKE_COMMAND} --build ${WORK_DIR}/example)
run_or_fail("running the example" ${WORK_DIR}/example/custom_metric ${config} 3)
if(NOT out MATCHES "0.95 +[0-9.]+ +[0-9.]+ +[0-9.]+")
  message(FATAL_ERROR "the example printed no table:\n${out}")
endif()
message(STATUS "${out}")
