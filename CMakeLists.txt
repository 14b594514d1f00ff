cmake_minimum_required(VERSION 3.25)
project(wormtune VERSION 0.12.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Bit-identical results need strict IEEE arithmetic: no fast-math, no native-CPU tuning
# (the latter also breaks Eigen's layout against the packaged Ceres). -ffp-contract=off
# stops the compiler from fusing a*b+c differently on different machines. -fno-math-errno
# changes no result (nothing reads errno); it lets sqrt compile to the (exactly rounded)
# instruction instead of a library call.
add_compile_options(-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno)
# The sanitizer suite (scripts/test.sh --sanitize builds it in build-asan/): AddressSanitizer
# with leak detection and UndefinedBehaviorSanitizer, which stops at the first report.
option(WORMTUNE_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(WORMTUNE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp 0.7 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# Optional: MPI (Debian's libopenmpi-dev) for the runner's MPI backend; without it (or with
# -DWORMTUNE_WITH_MPI=OFF) the runner keeps its threads, `wormtune --version` says so and
# the MPI tests are left out.
option(WORMTUNE_WITH_MPI "build the MPI backend where MPI is found" ON)
if(WORMTUNE_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

include(GNUInstallDirs)
enable_testing()
add_subdirectory(lib)
add_subdirectory(optim)
add_subdirectory(cli)
add_subdirectory(tests)
include(cmake/install.cmake)
