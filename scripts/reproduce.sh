#!/usr/bin/env bash
# The main job: installs what it needs, builds the CLI (only: the tests are built by
# scripts/test.sh), and reproduces the paper's controller comparison (Table 3,
# Figs. 7-12) into results/reproduce/. Extra arguments go to `wormtune reproduce` (see
# `build/cli/wormtune reproduce --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh wormtune
build/cli/wormtune reproduce "$@"
