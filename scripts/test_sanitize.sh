#!/usr/bin/env bash
# The whole test suite under AddressSanitizer (with LeakSanitizer) and UndefinedBehaviorSanitizer
# (which stops at its first report), built at -O1 -g1 in build-asan/. The config fuzzer
# runs 150 mutants here (a sanitized run is some 3x slower; the Release suite runs 2000).
# No leak needs a suppression: LeakSanitizer reports none, in our code or the system
# libraries (yaml-cpp, SUNDIALS), over the whole suite.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
# Without pagmo: its inline Eigen members, built here with ASan's aligned allocation, are
# freed by the uninstrumented libpagmo (a false "free of a pointer not malloc-ed" in
# cmaes::evolve); the Release suite runs the population methods.
# -O1 -g1 (ASan's advice; line tables are all a report's stack needs) compiles in half the
# time of RelWithDebInfo's -O2 -g (test_tune.cc: 24 s against 50 s of CPU), which is most of
# CI's time.
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
      -DWORMTUNE_SANITIZE=ON -DWORMTUNE_FUZZ_COUNT=150 -DWORMTUNE_WITH_PAGMO=OFF >/dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:check_initialization_order=1:strict_init_order=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j"$(nproc)"
