# optim: the shared runner and plans, objective functions, solver adapters (NLopt, Ceres,
# Ipopt, SUNDIALS), tuning and the reproduction of the paper (which write result files:
# wormtune_io).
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

file(GLOB optim_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(wormtune_optim ${optim_sources})
target_include_directories(wormtune_optim PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(wormtune_optim PUBLIC wormtune_core wormtune_io
                      PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial PkgConfig::IPOPT Ceres::ceres NLopt::nlopt)
