#!/usr/bin/env bash
# Configures and builds primshade with the `release` preset (CMakePresets.json: Release,
# Ninja, build/). Usage: scripts/build.sh [extra cmake -D arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
cmake --preset release "$@" >/dev/null
cmake --build --preset release -j "$jobs"
