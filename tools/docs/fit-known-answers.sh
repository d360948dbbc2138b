#!/usr/bin/env bash
# The fit's known-answer acceptance over many random styles (docs/fit.md): each seed bakes
# a random 2-4 layer style as a 128² MatCap, fits it, and relights both by ±30° about the
# view's X and Y axes. Prints a Markdown table: seed, true layers, fitted layers,
# reproduction ΔE_OK mean, worst relit p95, the mean ΔE_OK that removing the truth's least
# visible layer makes in the MatCap (near 0: the picture cannot tell it), pass (mean <= 1
# and p95 <= 3).
#
#   tools/docs/fit-known-answers.sh BUILD_DIR [SEEDS]
set -euo pipefail
build=${1:?usage: tools/docs/fit-known-answers.sh BUILD_DIR [SEEDS]}
echo "| seed | true layers | fitted layers | reproduction mean | worst relit p95 | least visible true layer | |"
echo "|---|---|---|---|---|---|---|"
PRIMSHADE_FIT_SEEDS=${2:-40} "$build/tests/fit/fit_tests" --gtest_also_run_disabled_tests \
  --gtest_filter='KnownAnswerSurvey.*' | grep -E '^\||^passed'
