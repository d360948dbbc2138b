#!/usr/bin/env bash
# Checks that the C++ sources are clang-format clean (.clang-format, clang-format 14).
#
#   tools/lint/check-format.sh           check (exit 1 and list the files that differ)
#   tools/lint/check-format.sh --fix     reformat them in place
set -euo pipefail
cd "$(dirname "$0")/../.."
fix=0
[[ ${1:-} == --fix ]] && fix=1
clang_format=${CLANG_FORMAT:-clang-format}

mapfile -t files < <(git ls-files --cached --others --exclude-standard -- \
    'src/*.cpp' 'src/*.hpp' 'include/*.hpp' 'apps/*.cpp' 'apps/*.hpp' 'tests/*.cpp' 'tests/*.hpp' \
    'bench/*.cpp' 'bench/*.hpp' 'examples/*.cpp' 'fuzz/*.cpp' 'fuzz/*.hpp' | sort -u)
bad=0
for f in "${files[@]}"; do
    [[ -f $f ]] || continue
    if ((fix)); then
        "$clang_format" -i "$f"
    elif ! "$clang_format" --dry-run --Werror "$f" >/dev/null 2>&1; then
        echo "not formatted: $f   (fix: $clang_format -i $f)"
        bad=$((bad + 1))
    fi
done
if ((bad)); then
    echo "check-format: $bad file(s) differ from .clang-format" >&2
    exit 1
fi
echo "check-format: ${#files[@]} files checked, clean"
