#!/usr/bin/env bash
# The format check before a commit, as run-tests.sh runs it: tools/lint/check-format.sh
# (--fix reformats in place).
exec "$(dirname "$0")/../tools/lint/check-format.sh" "$@"
