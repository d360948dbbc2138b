#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs the dependencies, builds, and renders
# the built-in scene with the built-in default style into out/primshade.png (headless
# OpenGL: a GPU through EGL where there is one, Mesa's llvmpipe otherwise).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
mkdir -p out
./build/apps/cli/primshade render -o out/primshade.png
echo "open $(pwd)/out/primshade.png"
