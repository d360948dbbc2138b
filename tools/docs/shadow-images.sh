#!/usr/bin/env bash
# Regenerates the pictures of docs/shadows.md (docs/images/shadows/): comic-shadows with and
# without its shadows, the key light's softness and strength, and the preset on the built-in
# scene and two foreign models.
#
#   tools/docs/shadow-images.sh [BUILD_DIR]      (default: build; needs BUILD_DIR/apps/cli/primshade)
#
# Needs ImageMagick (montage) and the Debian package assimp-testmodels.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
P="$build/apps/cli/primshade"
M=/usr/share/assimp/models
[[ -x $P ]] || { echo "shadow-images: $P not found (build first)" >&2; exit 1; }
command -v montage >/dev/null || { echo "shadow-images: ImageMagick's montage is missing" >&2; exit 1; }
out="$root/docs/images/shadows"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$out"
font=(-font DejaVu-Sans -pointsize 13)
preset="$root/styles/comic-shadows.json"

# A variant of comic-shadows: python3 EXPR over the parsed style `s`.
variant() {  # OUT EXPR
  python3 - "$preset" "$1" "$2" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
exec(sys.argv[3])
json.dump(s, open(sys.argv[2], "w"), indent=1)
PY
}

render() {  # STYLE OUT [MESH] [EXTRA...]
  local style=$1 png=$2
  shift 2
  "$P" render "$@" -s "$style" -o "$png" --size 400x300 --samples 4 -q
}

variant "$tmp/off.json" 'for l in s["layers"]: l["light"].pop("shadows", None)'
render "$tmp/off.json" "$tmp/off.png"
render "$preset" "$tmp/on.png"
montage "${font[@]}" -label 'without shadows' "$tmp/off.png" -label 'comic-shadows' "$tmp/on.png" \
  -tile 2x1 -geometry +4+4 "$out/comic-shadows-off-on.png"

# The key light alone over the base (the fill and highlight removed), one value each: the
# softness and the strength on a soft profile (a gradient: the penumbra shows).
key='s["layers"] = [s["layers"][1]]'
gradient='s["layers"][0].update({"cutoff": 120, "falloff": 45, "ramp": {"stops": [{"pos": 0, "color": "#ffd23f"}, {"pos": 1, "color": "#ee4266"}]}})'
args=()
for soft in 0 6 20; do
  variant "$tmp/soft$soft.json" "$key; $gradient; s['layers'][0]['light']['shadows'] = {'softness': $soft, 'strength': 1}"
  render "$tmp/soft$soft.json" "$tmp/soft$soft.png"
  args+=(-label "softness $soft°" "$tmp/soft$soft.png")
done
montage "${font[@]}" "${args[@]}" -tile 3x1 -geometry +4+4 "$out/softness.png"
args=()
for strength in 1 0.6 0.3; do
  variant "$tmp/str$strength.json" "$key; $gradient; s['layers'][0]['light']['shadows'] = {'softness': 4, 'strength': $strength}"
  render "$tmp/str$strength.json" "$tmp/str$strength.png"
  args+=(-label "strength $strength" "$tmp/str$strength.png")
done
montage "${font[@]}" "${args[@]}" -tile 3x1 -geometry +4+4 "$out/strength.png"

render "$preset" "$tmp/m0.png"
render "$preset" "$tmp/m1.png" "$M/BLEND/SuzanneSubdiv_252.blend" --up y --camera=-20,15,auto
render "$preset" "$tmp/m2.png" "$M/Collada/duck.dae" --up y --camera=-40,15,auto
montage "${font[@]}" -label 'built-in scene' "$tmp/m0.png" -label 'Suzanne (Blender)' "$tmp/m1.png" \
  -label 'duck (Collada)' "$tmp/m2.png" -tile 3x1 -geometry +4+4 "$out/comic-shadows.png"
ls -1 "$out"
