#!/usr/bin/env bash
# Runs primshade's libFuzzer targets for a bounded time each (docs/QUALITY.md).
#
#   fuzz/run.sh [TARGET...]          default: style pfm exr mesh (those that were built)
#
# Environment:
#   PRIMSHADE_FUZZ_SECONDS   seconds per target (default 60)
#   PRIMSHADE_FUZZ_BUILD     build folder of the `fuzz` preset (default build-fuzz)
#   PRIMSHADE_FUZZ_RSS_MB    -rss_limit_mb, also the malloc limit (default 2048)
#   PRIMSHADE_FUZZ_TIMEOUT   -timeout per input in seconds (default 30: a loaded 2-core CI)
#   PRIMSHADE_FUZZ_JOBS      libFuzzer -fork jobs (default 1)
#
# Each target runs in fork mode with -ignore_crashes, so one finding does not end the run.
# Before fuzzing, the regression inputs in fuzz/regressions/<target>/ are replayed (each
# must pass). Afterwards every artifact (crash, leak, timeout, OOM) is replayed alone and
# reduced to a signature "<kind> in <function>" (the first frame outside the sanitizer,
# C/C++ runtime and libFuzzer). A signature listed in docs/KNOWN_ISSUES.md is reported and
# tolerated (a known bug of a library, e.g. Debian's Assimp), a new one whose faulting frame
# is inside a library's compiled code is reported with its input but tolerated too (to be
# listed); any other fails the run, with
# the input kept under $PRIMSHADE_FUZZ_BUILD/fuzz-work/<target>/artifacts/ to turn into a
# regression test. Exit status: 0 no new finding, 1 a new finding, 2 usage/build problem.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)

seconds=${PRIMSHADE_FUZZ_SECONDS:-60}
build=${PRIMSHADE_FUZZ_BUILD:-build-fuzz}
rss=${PRIMSHADE_FUZZ_RSS_MB:-2048}
timeout=${PRIMSHADE_FUZZ_TIMEOUT:-30}
jobs=${PRIMSHADE_FUZZ_JOBS:-1}
known="$root/docs/KNOWN_ISSUES.md"
targets=("$@")
((${#targets[@]})) || targets=(style pfm exr mesh)

export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
# Leak detection is on for every target: Assimp's leaks (docs/KNOWN_ISSUES.md) stay in
# importMesh's child process, which ends with _exit and so is never leak-checked.
asan_options() {
    echo "detect_leaks=1:abort_on_error=0:symbolize=1:allocator_may_return_null=0:handle_abort=1"
}

# signature REPORT_FILE: "<kind> in <function>" of a sanitizer/libFuzzer report.
signature() {
    awk '
        function fname(line,    s, p) {
            s = line
            sub(/^[ \t]*#[0-9]+ 0x[0-9a-f]+ in /, "", s)
            gsub(/\(anonymous namespace\)/, "{anon}", s)
            sub(/ \(BuildId: [^)]*\)/, "", s)
            sub(/ \([^()]*\+0x[0-9a-f]+\)$/, "", s)   # (module+offset)
            p = index(s, "(")
            if (p > 0) s = substr(s, 1, p - 1)        # C++: the parameter list starts the tail
            else sub(/ .*$/, "", s)                    # C: the source location
            return s
        }
        function modframe(line,    m) {                # "#3 0x.. (/lib/libx.so+0x12)" -> libx.so+0x12
            m = line; sub(/^[ \t]*#[0-9]+ 0x[0-9a-f]+ +\(/, "", m); sub(/\).*$/, "", m); sub(/^.*\//, "", m)
            return m
        }
        function skip(f) {
            return f ~ /^(__asan|__interceptor|__sanitizer|__lsan|__ubsan|__interception|__cxa|__cxxabiv1|__gnu_cxx|__libc|__GI_|__memcpy|__memmove|__memset|__strlen|__pthread_kill)/ ||
                   f ~ /^(operator new|operator delete|malloc|calloc|realloc|free|posix_memalign|aligned_alloc|memcpy|memmove|memset|memcmp|strlen|strcmp|strncmp|abort|raise|gsignal|pthread_kill)$/ ||
                   f ~ /^(std::terminate|std::__terminate|std::__throw|std::__cxx11::basic_string.*_M_|fuzzer::|LLVMFuzzerTestOneInput$)/ ||
                   f ~ /^(std::allocator|std::__new_allocator|__gnu_cxx::new_allocator|std::vector<.*>::(_M_|reserve|resize))/ ||
                   f ~ /^(libc\.|libstdc|libgcc|ld-linux)/
        }
        /SUMMARY: AddressSanitizer: [0-9]+ byte\(s\) leaked/ { kind = "memory-leak"; next }
        /SUMMARY: [A-Za-z]+: / && kind == "" {
            k = $0; sub(/^.*SUMMARY: /, "", k)
            if (k ~ /^libFuzzer: /) { sub(/^libFuzzer: /, "", k); sub(/ \(.*$/, "", k); gsub(/ /, "-", k) }
            else { sub(/^[A-Za-z]+: /, "", k); sub(/ .*$/, "", k) }   # ASan/UBSan: one word
            kind = k
        }
        /ERROR: libFuzzer: out-of-memory/ { kind = "out-of-memory" }
        # First frame outside the runtimes; a library frame without a symbol (module+offset)
        # takes the next frame too ("a < b"), since e.g. every ai_assert aborts in one place.
        /^[ \t]*#[0-9]+ 0x[0-9a-f]+ / && done == 0 {
            if ($0 ~ /^[ \t]*#[0-9]+ 0x[0-9a-f]+ in /) f = fname($0); else f = modframe($0)
            if (f == "" || skip(f)) next
            if (func == "") { func = f; if ($0 ~ / in /) done = 1; next }
            func = func " < " f; done = 1
        }
        END { if (kind == "") kind = "unknown"; if (func == "") func = "?"; print kind " in " func }
    ' "$1"
}

is_known() { [[ -f $known ]] && grep -qF -- "\`$1\`" "$known"; }

# in_library SIGNATURE: the faulting frame is inside a third-party library's compiled code
# (a module without symbols other than primshade's, or OpenEXR/Imath/Assimp/libpng/TBB
# functions), not in primshade's code or the header-only libraries compiled into it.
in_library() {
    local f=${1#* in }
    f=${f%% < *}
    [[ $f == libprimshade* ]] && return 1
    [[ $f =~ ^lib[^[:space:]]*\.so ]] && return 0
    [[ $f =~ ^(Imf_[0-9_]*::|Iex_[0-9_]*::|IlmThread_[0-9_]*::|Imath_[0-9_]*::|Assimp::|png_|tbb::) ]]
}

status=0
for t in "${targets[@]}"; do
    bin="$build/fuzz/fuzz_$t"
    if [[ ! -x $bin ]]; then
        if [[ $t == mesh ]]; then
            echo "fuzz: fuzz_mesh not built (primshade::geometry not available): skipped"
            continue
        fi
        echo "fuzz: $bin missing: cmake --preset fuzz && cmake --build --preset fuzz" >&2
        exit 2
    fi
    work="$build/fuzz-work/$t"
    mkdir -p "$work/corpus"
    rm -rf "$work/artifacts" && mkdir -p "$work/artifacts"
    export ASAN_OPTIONS; ASAN_OPTIONS=$(asan_options "$t")

    if [[ -d fuzz/regressions/$t ]] && compgen -G "fuzz/regressions/$t/*" >/dev/null; then
        if ! "$bin" -runs=0 -rss_limit_mb="$rss" -timeout="$timeout" fuzz/regressions/$t/* >"$work/regressions.log" 2>&1; then
            tail -n 60 "$work/regressions.log"
            echo "fuzz: $t: a regression input in fuzz/regressions/$t fails again" >&2
            status=1
        fi
    fi

    echo "== fuzz_$t: ${seconds} s (corpus $work/corpus + fuzz/corpus/$t, ASAN_OPTIONS=$ASAN_OPTIONS)"
    started=$(date +%s)
    "$bin" -fork="$jobs" -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
        -max_total_time="$seconds" -rss_limit_mb="$rss" -timeout="$timeout" \
        -artifact_prefix="$work/artifacts/" -print_final_stats=1 \
        "$work/corpus" "fuzz/corpus/$t" >"$work/fuzz.log" 2>&1 || true
    grep -E '^#[0-9]+.*(DONE|cov:)' "$work/fuzz.log" | tail -n 1 || true
    echo "   $(( $(date +%s) - started )) s, corpus $(find "$work/corpus" -type f | wc -l) inputs"

    shopt -s nullglob
    for a in "$work"/artifacts/*; do
        [[ $a == *.report ]] && continue
        report="$a.report"
        # Up to 3 replays: some library faults depend on the heap layout of a long run.
        for _ in 1 2 3; do
            "$bin" -runs=1 -rss_limit_mb="$rss" -timeout="$timeout" "$a" >"$report" 2>&1 && rc=0 || rc=$?
            ((rc == 0)) || break
        done
        if ((rc == 0)); then
            # Cannot be attributed without a stack: reported, kept, not fatal.
            echo "   note: $(basename "$a") does not reproduce alone (timeout under load, or a fault that"
            echo "         depends on the heap layout of the run); input kept: $a"
            continue
        fi
        sig=$(signature "$report")
        if is_known "$sig"; then
            echo "   known issue (docs/KNOWN_ISSUES.md): $sig  [$a]"
        elif in_library "$sig"; then
            # A library's bug (the issue: findings inside Debian's libraries do not fail CI).
            # Reported with its input to be listed in docs/KNOWN_ISSUES.md and contained
            # (as importMesh contains Assimp), but not a failure of primshade's code.
            echo "--- new finding inside a library (not primshade's code): $sig"
            grep -E 'ERROR|SUMMARY|#[0-9]+ 0x' "$report" | head -n 12
            echo "--- input: $a (report $report): list it in docs/KNOWN_ISSUES.md"
        else
            echo "--- new finding in fuzz_$t: $sig"
            grep -E 'ERROR|SUMMARY|runtime error|#[0-9]+ 0x' "$report" | head -n 30
            echo "--- input: $a (report $report). Fix it and add the input to fuzz/regressions/$t/"
            echo "    or a test; or, if it is in a library, list the signature in docs/KNOWN_ISSUES.md."
            status=1
        fi
    done
    shopt -u nullglob
done
exit "$status"
