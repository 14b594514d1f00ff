# A study of your own against an installed wormtune:
#   cmake -S examples/custom_metric -B build-example -DCMAKE_PREFIX_PATH=<wormtune's prefix>
#   cmake --build build-example && build-example/custom_metric <prefix>/share/wormtune/configs/paper_sine_straight.yaml
cmake_minimum_required(VERSION 3.25)
project(custom_metric LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(wormtune 0.12 CONFIG REQUIRED)
add_executable(custom_metric custom_metric.cc)
target_link_libraries(custom_metric PRIVATE wormtune::optim)  # the runner; wormtune::core comes with it
