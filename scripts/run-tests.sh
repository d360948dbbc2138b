#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine: installs the dependencies, builds,
# runs every CTest test, then installs primshade into build/install and builds and runs
# the examples/ program against the installed package only.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
./scripts/install-deps.sh
./scripts/build.sh
jobs=$(nproc 2>/dev/null || echo 2)

echo "== unit, cli tests (Release)"
ctest --test-dir build --output-on-failure -j "$jobs"

echo "== installed package: cmake --install and examples/"
rm -rf build/install build/examples
cmake --install build --prefix build/install >/dev/null
cmake -S examples -B build/examples -G Ninja -DCMAKE_PREFIX_PATH="$(pwd)/build/install" >/dev/null
cmake --build build/examples
./build/examples/shade_example build/examples/example.png
test -s build/examples/example.png
./build/install/bin/primshade --version

echo "== all tests passed in $(( $(date +%s) - start )) s"
