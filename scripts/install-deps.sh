#!/usr/bin/env bash
# Installs primshade's dependencies from Debian 12 packages.
#
#   scripts/install-deps.sh           what the whole test suite needs (scripts/run-tests.sh, CI)
#   scripts/install-deps.sh --demo    what building primshade and primshade-editor and
#                                     rendering needs (scripts/run-demo.sh): no test, lint,
#                                     Python, Blender or GUI-test tools
#
# Idempotent: when every package is already present it only checks and returns.
set -euo pipefail

# Building the libraries, `primshade` and `primshade-editor`, and rendering headless.
demo=(
  build-essential cmake ninja-build pkg-config
  nlohmann-json3-dev libcli11-dev libopenexr-dev libimath-dev libstb-dev libpng-dev
  libtbb-dev libhwy-dev
  libeigen3-dev  # primshade::fit (the MatCap fit's least squares and Levenberg–Marquardt)
  libegl-dev libgl-dev libepoxy-dev libegl-mesa0 libgl1-mesa-dri
  libassimp-dev
  libglfw3-dev libimgui-dev
)
# The test suite on top: test frameworks, GLSL validation, test meshes, videos, the Python
# module and its tests, lint, sanitizers and fuzzers, the GUI, Blender and Slurm tests.
tests=(
  git python3 glslang-tools assimp-testmodels
  libgles2  # the GLSL ES 3.00 export on an OpenGL ES context (tests/gl/export_harness_test.cpp)
  ffmpeg  # render --frames to .mp4/.gif (Cli.FramesToVideos)
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
  clang libclang-rt-14-dev clang-tidy clang-format
  xvfb xauth xdotool fonts-dejavu-core
  imagemagick  # tools/docs/make-gallery.sh (montage), tests/gui (compare, import)
  blender  # tests/blender: Blender renders the passes headless (docs/blender.md)
  slurm-wlm munge  # tests/farm: a one-node Slurm cluster for `primshade submit slurm` (docs/farm.md)
  chromium  # tests/web: the web viewer in headless Chromium (software WebGL2; docs/web.md)
)
# The web viewer (integrations/web) is bundled with Node.js and npm (`npm ci` from its
# package-lock.json): Debian's unless a node and npm are already on the PATH.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  demo+=(nodejs npm)
fi

case ${1:-} in
  --demo) packages=("${demo[@]}") ;;
  "") packages=("${demo[@]}" "${tests[@]}") ;;
  *) echo "usage: scripts/install-deps.sh [--demo]" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y --no-install-recommends "${missing[@]}"
