#!/usr/bin/env bash
# Checks that the C++ sources are clang-format clean (.clang-format, clang-format 14).
#
#   scripts/check-format.sh           check (exit 1 and list the files that differ)
#   scripts/check-format.sh --fix     reformat them in place
#
# Files listed in scripts/format-pending.txt (one path or folder prefix a line, # comments)
# are checked but only reported: code whose owners have not reformatted it yet. Remove a
# line once its files are formatted; the list is meant to become empty.
set -euo pipefail
cd "$(dirname "$0")/.."
fix=0
[[ ${1:-} == --fix ]] && fix=1
clang_format=${CLANG_FORMAT:-clang-format}

pending=()
if [[ -f scripts/format-pending.txt ]]; then
    while IFS= read -r line; do
        line=${line%%#*}; line=${line//[[:space:]]/}
        [[ -n $line ]] && pending+=("$line")
    done <scripts/format-pending.txt
fi
is_pending() {
    local p
    for p in "${pending[@]}"; do [[ $1 == "$p"* ]] && return 0; done
    return 1
}

mapfile -t files < <(git ls-files --cached --others --exclude-standard -- \
    'src/*.cpp' 'src/*.hpp' 'include/*.hpp' 'apps/*.cpp' 'apps/*.hpp' 'tests/*.cpp' 'tests/*.hpp' \
    'bench/*.cpp' 'bench/*.hpp' 'examples/*.cpp' 'fuzz/*.cpp' 'fuzz/*.hpp' | sort -u)
bad=0; reported=0
for f in "${files[@]}"; do
    [[ -f $f ]] || continue
    if is_pending "$f"; then
        if ! "$clang_format" --dry-run --Werror "$f" >/dev/null 2>&1; then
            reported=$((reported + 1))
        fi
        continue
    fi
    if ((fix)); then
        "$clang_format" -i "$f"
    elif ! "$clang_format" --dry-run --Werror "$f" >/dev/null 2>&1; then
        echo "not formatted: $f   (fix: $clang_format -i $f)"
        bad=$((bad + 1))
    fi
done
((reported)) && echo "check-format: $reported pending file(s) not formatted yet (scripts/format-pending.txt)"
if ((bad)); then
    echo "check-format: $bad file(s) differ from .clang-format" >&2
    exit 1
fi
echo "check-format: ${#files[@]} files checked, clean"
