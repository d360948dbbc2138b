#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: installs what building and rendering need
# (scripts/install-deps.sh --demo: no test tools), builds primshade and primshade-editor
# without the tests, benchmarks and Python module, and renders the built-in scene with the
# built-in default style into out/primshade.png (headless OpenGL: a GPU through EGL where
# there is one, Mesa's llvmpipe otherwise). scripts/run-tests.sh later turns the tests,
# benchmarks and Python module on in the same build/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh --demo
./scripts/build.sh -DPRIMSHADE_BUILD_TESTS=OFF -DPRIMSHADE_BUILD_BENCH=OFF -DPRIMSHADE_BUILD_PYTHON=OFF
mkdir -p out
./build/apps/cli/primshade render -o out/primshade.png
echo "open $(pwd)/out/primshade.png"
echo "put primshade and primshade-editor on PATH: cmake --install build --prefix ~/.local (then ~/.local/bin)"
