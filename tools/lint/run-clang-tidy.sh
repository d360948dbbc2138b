#!/usr/bin/env bash
# clang-tidy (.clang-tidy) over every project source in a compile database, zero findings.
#
#   tools/lint/run-clang-tidy.sh [REGEX...]     default: every project file in the database
#
# Environment:
#   PRIMSHADE_TIDY_BUILD  build folder holding compile_commands.json (default build, the
#                         Release build scripts/build.sh makes)
#   PRIMSHADE_TIDY_JOBS   parallel clang-tidy processes (default: nproc)
#   PRIMSHADE_TIDY_CACHE  0: analyse every file, ignoring tools/lint/tidy-cache.txt (default 1)
#   PRIMSHADE_TIDY_UPDATE_CACHE  1: a run that passes updates tools/lint/tidy-cache.txt
#
# Exit 1 on any finding.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
build=${PRIMSHADE_TIDY_BUILD:-build}
jobs=${PRIMSHADE_TIDY_JOBS:-$(nproc 2>/dev/null || echo 2)}
db="$build/compile_commands.json"
if [[ ! -f $db ]]; then
    echo "run-clang-tidy: $db missing: configure first (scripts/build.sh)" >&2
    exit 2
fi

# Project files of the database (generated sources in build folders are not ours to lint).
mapfile -t all < <(python3 - "$db" "$root" <<'PY'
import json, os, sys
db, root = sys.argv[1], sys.argv[2]
seen = set()
for entry in json.load(open(db)):
    f = os.path.normpath(os.path.join(entry.get("directory", ""), entry["file"]))
    rel = os.path.relpath(f, root)
    if rel.startswith("..") or rel.split(os.sep)[0].startswith("build"):
        continue
    if rel not in seen:
        seen.add(rel)
        print(rel)
PY
)
strict=()
for f in "${all[@]}"; do
    if (($#)); then
        keep=0; for r in "$@"; do [[ $f =~ $r ]] && keep=1; done
        ((keep)) || continue
    fi
    strict+=("$f")
done

# run-clang-tidy takes regexes; anchor each file.
regexes() { local f; for f in "$@"; do printf '^%s$\n' "$(printf '%s' "$root/$f" | sed 's/[].[^$*+?(){}|\\]/\\&/g')"; done; }
tidy() {
    local out=$1; shift
    mapfile -t rx < <(regexes "$@")
    run-clang-tidy -j "$jobs" -p "$build" -quiet "${rx[@]}" 2>&1 | sed 's/\x1b\[[0-9;]*m//g' >"$out" && return 0
    return 1
}
findings() { grep -E '^/.*:[0-9]+:[0-9]+: (warning|error): ' "$1" | sort -u || true; }

start=$(date +%s)
status=0
log="$build/clang-tidy.log"

# The cache of clean files (tools/lint/tidy-cache.txt, "KEY FILE" lines): a strict file whose
# key (tools/lint/tidy-cache.py: its preprocessed translation unit, compile command,
# .clang-tidy files and clang-tidy's version) is listed was analysed with zero findings on
# exactly this input, and is not analysed again. A run that passes writes the cache with
# its files' keys to $build/tidy-cache.txt (and, with PRIMSHADE_TIDY_UPDATE_CACHE=1, to
# tools/lint/tidy-cache.txt). PRIMSHADE_TIDY_CACHE=0 analyses everything.
cache=tools/lint/tidy-cache.txt
declare -A cached=() keyOf=()
checked=("${strict[@]}")
hits=0
if [[ ${PRIMSHADE_TIDY_CACHE:-1} == 1 ]] && ((${#strict[@]})); then
    if [[ -f $cache ]]; then
        while read -r k f; do
            [[ -n $k && $k != \#* ]] && cached["$k $f"]=1
        done <"$cache"
    fi
    while read -r k f; do
        keyOf["$f"]=$k
    done < <(python3 tools/lint/tidy-cache.py keys "$db" "$root" "${strict[@]}")
    checked=()
    for f in "${strict[@]}"; do
        k=${keyOf["$f"]:-}
        if [[ -n $k && -n ${cached["$k $f"]:-} ]]; then
            hits=$((hits + 1))
        else
            checked+=("$f")
        fi
    done
    echo "run-clang-tidy: ${#strict[@]} strict file(s), $hits unchanged since analysed clean ($cache)," \
         "${#checked[@]} to analyse"
fi
if ((${#checked[@]})); then
    if ! tidy "$log" "${checked[@]}" || [[ -n $(findings "$log") ]]; then
        findings "$log"
        echo "run-clang-tidy: $(findings "$log" | wc -l) finding(s) (full log: $log)" >&2
        status=1
    fi
fi
if ((status == 0 && ${#keyOf[@]})); then
    # This run's strict files with their keys, and the cache's other entries as they were.
    {
        echo "# clang-tidy cache (tools/lint/run-clang-tidy.sh): files analysed with zero findings, by input key"
        {
            for entry in "${!cached[@]}"; do
                [[ -z ${keyOf["${entry#* }"]:-} ]] && echo "$entry"
            done
            for f in "${strict[@]}"; do
                [[ -n ${keyOf["$f"]:-} ]] && echo "${keyOf["$f"]} $f"
            done
        } | sort -k2
    } >"$build/tidy-cache.txt"
    if [[ ${PRIMSHADE_TIDY_UPDATE_CACHE:-0} == 1 ]]; then
        cp "$build/tidy-cache.txt" "$cache"
        echo "run-clang-tidy: $cache updated"
    fi
fi
echo "run-clang-tidy: ${#checked[@]} file(s) analysed strictly ($hits more unchanged since analysed clean)" \
     "in $(( $(date +%s) - start )) s, -j $jobs"
exit "$status"
