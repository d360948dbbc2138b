#!/usr/bin/env bash
# Mutation testing (docs/QUALITY.md, "Mutation testing"): applies one-line mutations to a
# copy of the source tree, one at a time, rebuilds the copy and runs the CTest labels that
# should notice, and reports each mutation as killed (a test failed), survived (every test
# passed), or invalid (the line is not in the file, or the mutant does not compile).
# Not in CI: each mutation costs a rebuild of the files that depend on it.
#
# Usage: tools/lint/mutation-test.sh [--list] [ID_REGEX]
#   --list      print the mutations and check that each applies, build nothing
#   ID_REGEX    run only the mutations whose id matches (grep -E), e.g. 'color|png'
# Environment:
#   PRIMSHADE_MUTATION_DIR   work folder (default /tmp/primshade-mutation): src/ is the copy
#                            of the working tree (tracked and untracked, not ignored files),
#                            <work>/src/build/ its Release build, laid out as a checkout's build/ so
#                            that ccache (CCACHE_BASEDIR set to the work folder) reuses what
#                            the checkout's build compiled
#   PRIMSHADE_MUTATION_JOBS  build and test jobs (default 2)
#   PRIMSHADE_MUTATION_TIMEOUT  seconds per test (default 300; a mutant may loop)
# Output: one line per mutation, a summary, and $PRIMSHADE_MUTATION_DIR/results.tsv
# (id, outcome, seconds, first failing test). Exit status 0 whatever the score.
set -euo pipefail
# Everything runs from main(), so that bash has read the whole script before it starts
# (editing the script during a run cannot then change the run).
main() {
root=$(cd "$(dirname "$0")/../.." && pwd)
work=${PRIMSHADE_MUTATION_DIR:-/tmp/primshade-mutation}
jobs=${PRIMSHADE_MUTATION_JOBS:-2}
timeout=${PRIMSHADE_MUTATION_TIMEOUT:-300}
python=/usr/bin/python3
[[ -x $python ]] || python=python3

list_only=0
if [[ ${1:-} == --list ]]; then
    list_only=1
    shift
fi
filter=${1:-.}

# ---------------------------------------------------------------------------------------
# The mutations: m ID FILE LABELS FROM TO
#   FILE    relative to the repository root; FROM must occur exactly once in it
#   LABELS  the CTest label regex to run (ctest -L): unit, cli, gl, render; the labels
#           whose tests exercise the code (gl and render cost the most time)
# Kinds: operators, constants, swapped arguments, a skipped check, a removed cleanup.
# The style-*-keys mutants keep the type check but skip the unknown-key check (checkObject
# runs only for non-objects), the build issue 13 describes.
ids=() files=() labels=() froms=() tos=()
m() {
    ids+=("$1") files+=("$2") labels+=("$3") froms+=("$4") tos+=("$5")
}

# core: colour, shading model, frame, style parser, files, camera
m color-encode-exponent  src/core/color.cpp "unit|cli|render" \
    'return linear <= 0.0031308 ? linear * 12.92 : 1.055 * std::pow(linear, 1.0 / 2.4) - 0.055;' \
    'return linear <= 0.0031308 ? linear * 12.92 : 1.055 * std::pow(linear, 1.0 / 2.2) - 0.055;'
m color-decode-threshold src/core/color.cpp "unit|cli" \
    'return encoded <= 0.04045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);' \
    'return encoded <= 0.4045 ? encoded / 12.92 : std::pow((encoded + 0.055) / 1.055, 2.4);'
m shading-smooth-offset  include/primshade/core/shading.hpp "unit|cli" \
    'return std::clamp((L.cutoff - u) / std::max(wu, 1e-6f) + 0.5f, 0.0f, 1.0f);' \
    'return std::clamp((L.cutoff - u) / std::max(wu, 1e-6f), 0.0f, 1.0f);'
m shading-screen-sign    include/primshade/core/shading.hpp "unit|cli" \
    'case BlendMode::Screen: return C + a * (K - C * K);' \
    'case BlendMode::Screen: return C + a * (K + C * K);'
m shading-darken-minmax  include/primshade/core/shading.hpp "unit|cli" \
    'case BlendMode::Darken: return C + a * (std::min(C, K) - C);' \
    'case BlendMode::Darken: return C + a * (std::max(C, K) - C);'
m shading-transparent-alpha include/primshade/core/shading.hpp "unit|cli" \
    'return A > 0.0f ? Rgba{C.r, C.g, C.b, A} : Rgba{0, 0, 0, 0};' \
    'return A > 0.0f ? Rgba{C.r, C.g, C.b, 1.0f} : Rgba{0, 0, 0, 0};'
m frame-gamma-threshold  src/core/frame.cpp "unit|cli" \
    'const double fEff = std::max(falloffRad, 0.01 * kDegToRad);' \
    'const double fEff = std::max(falloffRad, 0.1 * kDegToRad);'
m frame-light-view-space src/core/frame.cpp "unit|cli" \
    'if (light.space == LightSpace::View || !ctx.worldToCamera) {' \
    'if (light.space != LightSpace::Object || !ctx.worldToCamera) {'
m frame-ramp-domain      src/core/frame.cpp "unit|cli" \
    'u.rampScale = static_cast<float>(ramp.domain == RampDomain::Cutoff ? 1.0 / cutoff : 1.0 / std::numbers::pi);' \
    'u.rampScale = static_cast<float>(ramp.domain == RampDomain::Cutoff ? 1.0 / std::numbers::pi : 1.0 / cutoff);'
m style-curvature-keys   src/core/style_read.cpp unit \
    'if (!checkObject(value, path, SchemaObject::Curvature)) {' \
    'if (!value.is_object() && !checkObject(value, path, SchemaObject::Curvature)) {'
m style-ramp-keys        src/core/style_read.cpp unit \
    'if (!checkObject(value, path, SchemaObject::Ramp)) {' \
    'if (!value.is_object() && !checkObject(value, path, SchemaObject::Ramp)) {'
m style-stop-order       src/core/style_read.cpp unit \
    'if (previous && *pos < *previous) {' \
    'if (previous && *pos < *previous - 0.5) {'
m style-elevation-domain src/core/style_read.cpp unit \
    'if (auto p = readParam(*elevation, memberPath(path, "elevation"), {-90, 90}, false)) {' \
    'if (auto p = readParam(*elevation, memberPath(path, "elevation"), {-90, 180}, false)) {'
m style-suggest-distance src/core/strict_json.cpp unit \
    'const std::size_t allowed = std::max<std::size_t>(1, std::max(word.size(), candidate.size()) / 3);' \
    'const std::size_t allowed = std::max<std::size_t>(1, std::max(word.size(), candidate.size()) / 1);'
m file-cleanup-removed   src/core/file_io.cpp "unit|cli" \
    'fs::remove(e.temporary, ec);' \
    'static_cast<void>(e);'
m file-size-limit        src/core/file_io.cpp "unit|cli" \
    'if (static_cast<std::uintmax_t>(size) > maxBytes) {' \
    'if (static_cast<std::uintmax_t>(size) > maxBytes + 1) {'
m camera-fit-distance    src/core/camera.cpp "unit|render" \
    'const double fitDistance = R / std::sin(halfFov);' \
    'const double fitDistance = R / std::tan(halfFov);'
m camera-near-plane      src/core/camera.cpp "unit|render" \
    'cam.near = std::max(distance - R - margin, cam.far * 1e-4);' \
    'cam.near = std::max(distance - R + margin, cam.far * 1e-4);'

# cpu: SIMD engine, footprints, encodings
m kernel-encode-exponent src/cpu/kernel_encode.cpp "unit|cli" \
    'const V curve = hn::MulSub(hn::Set(d, 1.055f), hn::Exp(d, hn::Mul(hn::Log(d, x), hn::Set(d, 1.0f / 2.4f))),' \
    'const V curve = hn::MulSub(hn::Set(d, 1.055f), hn::Exp(d, hn::Mul(hn::Log(d, x), hn::Set(d, 1.0f / 2.2f))),'
m kernel-decode-slope    src/cpu/kernel_encode.cpp "unit|cli" \
    'return hn::IfThenElse(hn::Le(x, hn::Set(d, 0.04045f)), hn::Div(x, hn::Set(d, 12.92f)), curve);' \
    'return hn::IfThenElse(hn::Le(x, hn::Set(d, 0.04045f)), hn::Div(x, hn::Set(d, 12.0f)), curve);'
m kernel-premultiply     src/cpu/kernel_encode.cpp "unit|cli" \
    'b = hn::Mul(b, a);' \
    'b = hn::Mul(b, hn::Set(d, 1.0f));'
m kernel-screen-swap     src/cpu/kernel_steps-inl.h "unit|cli" \
    'case BlendMode::Screen: return hn::MulAdd(a, hn::NegMulAdd(C, K, K), C);' \
    'case BlendMode::Screen: return hn::MulAdd(a, hn::NegMulAdd(C, K, C), K);'
m kernel-smooth-offset   src/cpu/kernel_steps-inl.h "unit|cli" \
    'return clampV(hn::MulAdd(hn::Sub(vec(d, L.cutoff), u), inv, hn::Set(d, 0.5f)), hn::Zero(d), hn::Set(d, 1.0f));' \
    'return clampV(hn::MulAdd(hn::Sub(vec(d, L.cutoff), u), inv, hn::Set(d, 0.4f)), hn::Zero(d), hn::Set(d, 1.0f));'
m kernel-ramp-spread     src/cpu/kernel_steps-inl.h "unit|cli" \
    'const V linear = clampV(hn::MulAdd(hn::Sub(p, pos), invW, half), zero, one);' \
    'const V linear = clampV(hn::MulAdd(hn::Sub(p, pos), hn::Add(invW, invW), half), zero, one);'
m cpu-footprint-dx       src/cpu/shade.cpp "unit|cli" \
    'dx = f[base + 1] - f[base];' \
    'dx = f[x0 + 1] - f[x0];'
m cpu-footprint-coverage src/cpu/shade.cpp "unit|cli" \
    'if (x0 + 1 < width && cov[base + 1] > 0.0f) {' \
    'if (x0 + 1 < width) {'
m cpu-linear-premultiply src/cpu/shade.cpp "unit|cli" \
    '                   frame.transparent != 0);' \
    '                   false);'
m cpu-screen-depth-test  src/cpu/shade.cpp "unit|cli|gl" \
    'return std::abs(depth(nb) - zc) <= 0.01f * std::abs(zc);' \
    'return std::abs(depth(nb) - zc) <= 0.5f * std::abs(zc);'

# image: PNG, PFM, EXR, G-buffer checks
m png-rounding           src/image/png.cpp "unit|cli" \
    'return static_cast<std::uint8_t>(std::floor(255.0 * static_cast<double>(x) + 0.5));' \
    'return static_cast<std::uint8_t>(std::floor(255.0 * static_cast<double>(x)));'
m pfm-endianness         src/image/pfm.cpp "unit|cli" \
    'h.littleEndian = scale < 0.0;' \
    'h.littleEndian = scale > 0.0;'
m gbuffer-coverage-check src/image/gbuffer_io.cpp "unit|cli" \
    'if (!(a >= 0.0f && a <= 1.0f)) {' \
    'if (!(a >= 0.0f)) {'
m gbuffer-zero-p-check   src/image/gbuffer_io.cpp "unit|cli" \
    'if (x * x + y * y + z * z < 1e-24) {' \
    'if (x * x + y * y + z * z < 0) {'

# geometry: normals, curvature
m normals-crease-compare src/geometry/normals.cpp "unit|render" \
    'if (detail::dot(faceNormal[topo.incident[first + f]], faceNormal[topo.incident[first + g]]) < cosCrease)' \
    'if (detail::dot(faceNormal[topo.incident[first + f]], faceNormal[topo.incident[first + g]]) > cosCrease)'
m curvature-voronoi-area src/geometry/curvature.cpp "unit|render" \
    'area += 0.125 * (detail::dot(eij, eij) * cotK + detail::dot(eik, eik) * cotJ);' \
    'area += 0.25 * (detail::dot(eij, eij) * cotK + detail::dot(eik, eik) * cotJ);'

# gl: shaders and renderer
m glsl-screen-sign       src/shaders/shading.glsl "gl" \
    'return C + a * (K - C * K);' \
    'return C + a * (K + C * K);'
m glsl-smooth-offset     src/shaders/shading.glsl "gl" \
    'return clamp((L.cutoff - u) / max(wu, 1e-6) + 0.5, 0.0, 1.0);' \
    'return clamp((L.cutoff - u) / max(wu, 1e-6) + 0.4, 0.0, 1.0);'
m glsl-footprint-dy      src/shaders/shading.glsl "gl" \
    'float dy = k - q.qx * dFdxFine(k);        // f(0,1) - f(0,0)' \
    'float dy = k;'
m glsl-backface-flip     src/shaders/gbuffer.frag.glsl "gl|render" \
    'if (!gl_FrontFacing) {' \
    'if (false) {'
m gl-depth-test          src/gl/renderer.cpp "gl|render" \
    'glDepthFunc(GL_LESS);' \
    'glDepthFunc(GL_GREATER);'

# render and CLI
m render-resolve-premul  src/render/render.cpp "render" \
    'const float a = transparent ? px[3] : 1.0f;' \
    'const float a = 1.0f;'
m cli-aov-stem-index     apps/cli/commands.cpp "cli" \
    'const std::string stem = "layer" + std::to_string(frame.layers[i].sourceIndex);' \
    'const std::string stem = "layer" + std::to_string(i);'
m cli-pfm-channels       apps/cli/commands.cpp "cli|render" \
    'case OutputFormat::Pfm: writePfm(path, cpu::encodeLinear(shaded, frame, 3)); return;' \
    'case OutputFormat::Pfm: writePfm(path, cpu::encodeDisplay(shaded, frame)); return;'

# ---------------------------------------------------------------------------------------

# count FILE FROM: how many times FROM occurs in FILE (0 when the file is missing).
count() {
    [[ -f $1 ]] || { echo 0; return; }
    "$python" -c 'import sys; print(open(sys.argv[1], encoding="utf-8").read().count(sys.argv[2]))' "$1" "$2"
}
# apply FILE FROM TO: replaces the one occurrence, keeping the file's other bytes.
apply() {
    "$python" - "$1" "$2" "$3" <<'EOF'
import sys
path, old, new = sys.argv[1:4]
text = open(path, encoding="utf-8").read()
open(path, "w", encoding="utf-8").write(text.replace(old, new, 1))
EOF
}

selected=()
for i in "${!ids[@]}"; do
    [[ ${ids[$i]} =~ $filter ]] && selected+=("$i")
done
echo "${#selected[@]} of ${#ids[@]} mutations selected"

if [[ $list_only == 1 ]]; then
    bad=0
    for i in "${selected[@]}"; do
        n=$(count "$root/${files[$i]}" "${froms[$i]}")
        state=ok
        [[ $n == 1 ]] || { state="NOT APPLICABLE ($n matches)"; bad=1; }
        printf '%-26s %-40s %-16s %s\n' "${ids[$i]}" "${files[$i]}" "${labels[$i]}" "$state"
    done
    exit $bad
fi

# The copy: every tracked or untracked, not ignored file of the working tree. Only files
# whose bytes differ are copied (with a new time stamp), so a rerun rebuilds only what
# changed, and a copy left mutated by an interrupted run is restored and rebuilt.
mkdir -p "$work/src"
(cd "$root" && git ls-files -z --cached --others --exclude-standard) | "$python" -c '
import os, shutil, sys
src, dst = sys.argv[1], sys.argv[2]
for rel in sys.stdin.buffer.read().decode().split("\0"):
    a, b = os.path.join(src, rel), os.path.join(dst, rel)
    if not rel or not os.path.isfile(a):
        continue
    with open(a, "rb") as f:
        data = f.read()
    if os.path.isfile(b):
        with open(b, "rb") as f:
            if f.read() == data:
                continue
    os.makedirs(os.path.dirname(b), exist_ok=True)
    with open(b, "wb") as f:
        f.write(data)
    shutil.copymode(a, b)
' "$root" "$work/src"
# A run interrupted with a mutant applied: its file is restored above, but its object
# files are newer than the restored bytes; a new time stamp makes the build redo them.
if [[ -f $work/applied ]]; then
    touch "$work/src/$(cat "$work/applied")"
    rm -f "$work/applied"
fi
launcher=()
if command -v ccache >/dev/null; then
    launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
    export CCACHE_BASEDIR=$work
fi
build="$work/src/build"
cmake -S "$work/src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DPRIMSHADE_BUILD_BENCH=OFF \
    "${launcher[@]}" >"$work/configure.log"
echo "baseline build and tests (the unmutated copy must pass)"
if ! cmake --build "$build" -j "$jobs" >"$work/build.log" 2>&1; then
    echo "the unmutated copy does not build: $work/build.log" >&2
    exit 1
fi
if ! ctest --test-dir "$build" -j "$jobs" --timeout "$timeout" >"$work/baseline.log" 2>&1; then
    echo "the unmutated copy fails its tests: $work/baseline.log" >&2
    exit 1
fi

results="$work/results.tsv"
: >"$results"
killed=0 survived=0 invalid=0
survivors=()
for i in "${selected[@]}"; do
    id=${ids[$i]} file="$work/src/${files[$i]}"
    t0=$(date +%s)
    n=$(count "$file" "${froms[$i]}")
    if [[ $n != 1 ]]; then
        outcome="invalid" detail="FROM matches $n times"
    else
        cp -p "$file" "$work/original"
        echo "${files[$i]}" >"$work/applied"
        apply "$file" "${froms[$i]}" "${tos[$i]}"
        if ! cmake --build "$build" -j "$jobs" >"$work/mutant-build.log" 2>&1; then
            outcome="invalid" detail="does not compile"
        elif ctest --test-dir "$build" -L "${labels[$i]}" -j "$jobs" --timeout "$timeout" \
            --stop-on-failure >"$work/mutant-test.log" 2>&1; then
            outcome="survived" detail=""
        else
            outcome="killed"
            detail=$(grep -m1 -E '\*\*\*Failed|\*\*\*Timeout|\(Failed\)|\(Timeout\)|Exception' "$work/mutant-test.log" |
                sed -E 's/^ *[0-9]+\/[0-9]+ Test +#[0-9]+: //; s/ +\.\.\.+.*//' || true)
        fi
        # Restore the original bytes with a new time stamp, so the next build recompiles it.
        cp "$work/original" "$file"
        touch "$file"
        rm -f "$work/applied"
    fi
    secs=$(( $(date +%s) - t0 ))
    case $outcome in
        killed) killed=$((killed + 1)) ;;
        survived) survived=$((survived + 1)); survivors+=("$id") ;;
        *) invalid=$((invalid + 1)) ;;
    esac
    printf '%-26s %-9s %4d s  %s\n' "$id" "$outcome" "$secs" "$detail"
    printf '%s\t%s\t%s\t%s\n' "$id" "$outcome" "$secs" "$detail" >>"$results"
done
# Leave the copy's build matching the sources.
cmake --build "$build" -j "$jobs" >/dev/null 2>&1 || true

valid=$((killed + survived))
echo "killed $killed, survived $survived, invalid $invalid; score $killed/$valid"
[[ ${#survivors[@]} == 0 ]] || echo "survivors: ${survivors[*]}"
}
main "$@"
