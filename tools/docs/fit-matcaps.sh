#!/usr/bin/env bash
# Fits every MatCap Blender ships (Debian blender-data, CC0) with `primshade fit` and writes
# the table and contact sheet of docs/fit.md: for each MatCap its layer count, reproduction
# error (ΔE_OK mean and p95) and time; the sheet shows the MatCap, the fit, and the fit
# relit by +30° about the view's X and Y axes.
#
#   tools/docs/fit-matcaps.sh BUILD_DIR OUT_DIR [MATCAP_DIR]
# FIT_ARGS: more options for every fit (e.g. "--budget 0" for a result that does not
# depend on the machine's load).
set -euo pipefail
build=${1:?usage: tools/docs/fit-matcaps.sh BUILD_DIR OUT_DIR [MATCAP_DIR]}
out=${2:?usage: tools/docs/fit-matcaps.sh BUILD_DIR OUT_DIR [MATCAP_DIR]}
dir=${3:-/usr/share/blender/datafiles/studiolights/matcap}
primshade="$build/apps/cli/primshade"
mkdir -p "$out"
table="$out/table.md"
echo "| MatCap | layers | ΔE_OK mean | ΔE_OK p95 | wall (s) | CPU (s) | verdict |" >"$table"
echo "|---|---|---|---|---|---|---|" >>"$table"
rows=()
for f in "$dir"/*.exr; do
  name=$(basename "$f" .exr)
  # Wall and CPU time (user + sys) of the whole command (the preview's bakes take milliseconds).
  # shellcheck disable=SC2086
  /usr/bin/time -f "%e %U %S" -o "$out/$name.time" "$primshade" fit "$f" -o "$out/$name.json" \
    --preview "$out/$name.preview.png" -q ${FIT_ARGS:-} 2>"$out/$name.log" || true
  read -r wall user sys <"$out/$name.time"
  line=$("$primshade" validate "$out/$name.json" >/dev/null 2>&1 && python3 - "$out/$name.json" "$out/$name.log" <<'PY'
import json, re, sys
s = json.load(open(sys.argv[1]))
log = open(sys.argv[2]).read()
m = re.search(r"layers?, reproduction ΔE_OK mean ([0-9.]+), p95 ([0-9.]+)", s.get("description", "") + log)
print(len(s["layers"]), m.group(1) if m else "", m.group(2) if m else "",
      "not expressible" if "cannot express" in log else "fitted")
PY
) || line="- - - failed"
  read -r layers mean p95 verdict <<<"$line"
  printf "| %s | %s | %s | %s | %.1f | %.1f | %s |\n" "$name" "$layers" "$mean" "$p95" "$wall" \
    "$(echo "$user + $sys" | bc)" "$verdict" >>"$table"
  # Tiles of the preview (MatCap, fit, difference, +X, -X, +Y, -Y; 256 px, 4 px apart):
  # the MatCap, the fit, relit +30° about X and about Y, at 96 px.
  convert "$out/$name.preview.png" \
    \( -clone 0 -crop 256x256+0+0 \) \( -clone 0 -crop 256x256+260+0 \) \
    \( -clone 0 -crop 256x256+780+0 \) \( -clone 0 -crop 256x256+1300+0 \) \
    -delete 0 -resize 96x96 +append "$out/$name.row.png"
  rows+=("$out/$name.row.png")
done
montage "${rows[@]}" -tile 2x -geometry +6+6 -background white "$out/contact_sheet.png"
cat "$table"
