#!/usr/bin/env bash
# The test command: installs what it needs, builds, and runs the whole test suite (Release,
# build/). With --sanitize it then runs the same suite built with AddressSanitizer (leak
# detection on) and UndefinedBehaviorSanitizer in build-asan/, as CI does (.ci/run).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)"
if [ "${1:-}" = "--sanitize" ]; then
  scripts/test_sanitize.sh
fi
