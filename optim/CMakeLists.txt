# optim: everything built on the simulation core, a folder per idea (one library,
# wormtune_optim; the arrows are the only includes allowed between folders):
#   run/        the shared runner, plans and YAML job reading      -> core, io
#   analysis/   the SHC network without the body (SUNDIALS CVODE)  -> core
#   fit/        the sine fit (Ceres), its loop and the fit-sine job -> run
#   reproduce/  the paper reproduction and a plan's fitted entries  -> run, fit
#   tune/       objectives, parameters, the evaluation log, tune (NLopt) -> run, analysis
#   sweep/      designs (grid, LHS, Sobol) and sweep jobs on the tuning objective -> tune
#   gait/       no-slip gaits: problem, Hessian, starts, solution, job (Ipopt) -> run
#   compare/    compare's table of whatever the other commands wrote -> core
# Result files are written through wormtune_io.
# SUNDIALS 6.4 (Debian); SUNDIALS::cvode and ::nvecserial alias the shared libraries.
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial)
# Ipopt 3.11 (Debian's coinor-libipopt-dev) for the no-slip gaits (ipopt_adapter.cc).
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# Ceres 2.1 (Debian) for the sine fit; never with -march=native (see the top CMakeLists).
find_package(Ceres 2.1 REQUIRED)
# NLopt 2.7 (Debian's libnlopt-cxx-dev): NLopt::nlopt; nlopt.hpp wraps its C API (StoGO,
# which only the nlopt_cxx build has, is not used).
find_package(NLopt 2.7 REQUIRED)

# pagmo2 2.18 (Debian's libpagmo-dev), optional: the population methods of tune/
# (pagmo_adapter.cc); a build without it keeps working, their names then say pagmo is not
# built in. -DWORMTUNE_WITH_PAGMO=OFF builds without it on a machine that has it.
option(WORMTUNE_WITH_PAGMO "tune's population methods from pagmo2 (if found)" ON)
if(WORMTUNE_WITH_PAGMO)
  find_package(pagmo CONFIG QUIET)
endif()

set(optim_folders run analysis fit reproduce tune sweep gait compare)
list(TRANSFORM optim_folders APPEND /*.cc OUTPUT_VARIABLE optim_globs)
list(TRANSFORM optim_globs PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
file(GLOB optim_sources CONFIGURE_DEPENDS ${optim_globs})
# MPI (found at the top) for the runner's MPI backend, run/mpi_pool.cc.
if(NOT MPI_CXX_FOUND)
  list(FILTER optim_sources EXCLUDE REGEX "/run/mpi_pool\\.cc$")
endif()
add_library(wormtune_optim ${optim_sources})
target_include_directories(wormtune_optim PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(wormtune_optim PROPERTIES EXPORT_NAME optim)
target_link_libraries(wormtune_optim PUBLIC wormtune_core wormtune_io
                      PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial PkgConfig::IPOPT Ceres::ceres NLopt::nlopt)
if(MPI_CXX_FOUND)
  target_link_libraries(wormtune_optim PRIVATE MPI::MPI_CXX)
  target_compile_definitions(wormtune_optim PUBLIC WORMTUNE_MPI)
endif()
if(WORMTUNE_WITH_PAGMO AND pagmo_FOUND)
  target_link_libraries(wormtune_optim PRIVATE Pagmo::pagmo)
  target_compile_definitions(wormtune_optim PRIVATE WORMTUNE_HAVE_PAGMO)
  message(STATUS "pagmo2 ${pagmo_VERSION}: tune's population methods (cmaes, xnes, pso, sade)")
  set(WORMTUNE_PAGMO_BUILT ON PARENT_SCOPE)  # the tests of those methods
else()
  message(STATUS "pagmo2 not used: tune's population methods are not built in")
endif()
