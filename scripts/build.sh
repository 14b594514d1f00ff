#!/usr/bin/env bash
# Installs the dependencies and builds wormtune (Release) into build/: everything, or only
# the targets named (scripts/build.sh wormtune builds the CLI and the libraries it needs).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build build -j"$(nproc)" "${targets[@]}"
