#!/usr/bin/env bash
# The whole test suite on a fresh Debian 12 machine (what CI runs, docs/QUALITY.md):
#  1. installs the dependencies, builds Release in build/, runs every CTest test, then
#     installs primshade into build/install and builds and runs examples/ against it;
#  2. clang-format and clang-tidy over the project sources (zero findings);
#  3. the sanitizer suite: the `asan` preset (ASan + UBSan) in build-asan/, every test,
#     leak detection on except for the gl and render labels (Mesa leaks a little at unload);
#  4. the libFuzzer targets (the `fuzz` preset, build-fuzz/), each for a bounded time.
# A skipped test fails the run (a missing test dependency must not pass silently), and so
# does a missing glslangValidator (PRIMSHADE_REQUIRE_GLSLANG=ON). The last lines give each
# stage's time; docs/QUALITY.md has the budget (the whole run under 40 minutes on 2 cores).
#
#   scripts/run-tests.sh           everything above (CI)
#   scripts/run-tests.sh --quick   1 only without the installed package: install, build,
#                                  the Release tests (a few minutes; before every commit)
#
# Environment:
#   PRIMSHADE_FUZZ_SECONDS  seconds per fuzz target (default 30; 0 skips fuzzing)
#   PRIMSHADE_SKIP_ASAN=1   skip step 3;  PRIMSHADE_SKIP_LINT=1  skip step 2
set -euo pipefail
cd "$(dirname "$0")/.."
quick=0
case ${1:-} in
    --quick) quick=1 ;;
    "") ;;
    *) echo "usage: scripts/run-tests.sh [--quick]" >&2; exit 2 ;;
esac
start=$(date +%s)
jobs=$(nproc 2>/dev/null || echo 2)
stage_names=() stage_seconds=()
stage_name="" stage_start=$start
stage() {
    local now
    now=$(date +%s)
    if [[ -n $stage_name ]]; then
        stage_names+=("$stage_name")
        stage_seconds+=($((now - stage_start)))
    fi
    stage_name=$1 stage_start=$now
    echo "== $1  [$((now - start)) s]"
}
summary() {
    stage "done"
    echo "== stage times"
    local i
    for i in "${!stage_names[@]}"; do
        printf '%6d s  %s\n' "${stage_seconds[$i]}" "${stage_names[$i]}"
    done
    printf '%6d s  total\n' "$(($(date +%s) - start))"
}
# run_ctest LOG ARGS...: ctest, then a failure when any test was skipped.
run_ctest() {
    local log=$1
    shift
    ctest "$@" 2>&1 | tee "$log"
    local skipped
    skipped=$(grep -E '^[[:space:]]*[0-9]+ - .* \(Skipped\)$' "$log" || true)
    if [[ -n $skipped ]]; then
        echo "run-tests: skipped tests fail the run (a test dependency is missing?):" >&2
        echo "$skipped" >&2
        exit 1
    fi
}

stage "install dependencies"
./scripts/install-deps.sh
stage "Release build"
./scripts/build.sh -DPRIMSHADE_REQUIRE_GLSLANG=ON -DPRIMSHADE_BUILD_TESTS=ON -DPRIMSHADE_BUILD_BENCH=ON -DPRIMSHADE_BUILD_PYTHON=ON

stage "unit, cli, gl, render tests (Release)"
run_ctest build/ctest-release.log --test-dir build --output-on-failure -j "$jobs"
if [[ $quick == 1 ]]; then
    summary
    exit 0
fi

stage "installed package: cmake --install and examples/"
rm -rf build/install build/examples
cmake --install build --prefix build/install >/dev/null
cmake -S examples -B build/examples -G Ninja -DCMAKE_PREFIX_PATH="$(pwd)/build/install" >/dev/null
cmake --build build/examples
./build/examples/shade_example build/examples/example.png
test -s build/examples/example.png
./build/install/bin/primshade --version
# The installed Python package (python/CMakeLists.txt), when the module was built.
for site in build/install/lib/python3*/site-packages; do
    if [[ -d $site/primshade ]]; then
        (cd build && PYTHONPATH="$(pwd)/../$site" /usr/bin/python3 -c \
            'import primshade; print("installed primshade", primshade.__version__, primshade.shade(primshade.analytic_gbuffer(16, 16), "builtin:comic").shape)')
    fi
done

if [[ ${PRIMSHADE_SKIP_LINT:-0} != 1 ]]; then
    stage "clang-format"
    ./tools/lint/check-format.sh
    stage "clang-tidy (build/compile_commands.json)"
    ./tools/lint/run-clang-tidy.sh
fi

if [[ ${PRIMSHADE_SKIP_ASAN:-0} != 1 ]]; then
    stage "sanitizer build (preset asan: ASan + UBSan, build-asan/)"
    cmake --preset asan >/dev/null
    cmake --build --preset asan -j "$jobs"
    # The presets set ASAN_OPTIONS: detect_leaks=1 for every label but gl and render, 0 for those.
    stage "sanitizer suite, all labels but gl and render (detect_leaks=1)"
    run_ctest build-asan/ctest-asan.log --preset asan -j "$jobs"
    stage "sanitizer suite, gl and render labels (detect_leaks=0: Mesa)"
    run_ctest build-asan/ctest-asan-gl.log --preset asan-gl -j "$jobs" --no-tests=ignore
fi

fuzz_seconds=${PRIMSHADE_FUZZ_SECONDS:-30}
if [[ $fuzz_seconds != 0 ]]; then
    stage "fuzzers (preset fuzz: clang, libFuzzer, build-fuzz/), ${fuzz_seconds} s each"
    cmake --preset fuzz >/dev/null
    cmake --build --preset fuzz -j "$jobs"
    PRIMSHADE_FUZZ_SECONDS=$fuzz_seconds ./fuzz/run.sh
fi

summary
echo "== all tests passed in $(($(date +%s) - start)) s"
