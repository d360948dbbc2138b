#!/usr/bin/env bash
# Regenerates the gallery: docs/gallery.md, docs/images/gallery/ (every preset on three
# models, its profile plot, frame strips of the dynamic ones, the contact sheet the
# README opens with) and docs/images/model/ (the parameter pictures of docs/MODEL.md).
#
#   tools/docs/make-gallery.sh [BUILD_DIR]      (default: build; needs BUILD_DIR/apps/cli/primshade)
#
# Needs ImageMagick (montage, convert) and the Debian package assimp-testmodels.
set -euo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
P="$build/apps/cli/primshade"
M=/usr/share/assimp/models
[[ -x $P ]] || { echo "make-gallery: $P not found (build first: cmake --build build)" >&2; exit 1; }
command -v montage >/dev/null || { echo "make-gallery: ImageMagick's montage is missing (apt-get install imagemagick)" >&2; exit 1; }
for f in "$M/BLEND/SuzanneSubdiv_252.blend" "$M/Collada/duck.dae"; do
  [[ -f $f ]] || { echo "make-gallery: $f missing (apt-get install assimp-testmodels)" >&2; exit 1; }
done

out="$root/docs/images/gallery"
modelOut="$root/docs/images/model"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
rm -rf "$out" "$modelOut"
mkdir -p "$out" "$modelOut"

tile=240x180
font=(-font DejaVu-Sans -pointsize 11)
# The three models: the built-in shapes, Suzanne (Blender), the Collada duck.
models=("" "$M/BLEND/SuzanneSubdiv_252.blend" "$M/Collada/duck.dae")
cameras=("30,20,auto" "-20,15,auto" "-40,15,auto")
ups=(y y y)

render() {  # STYLE OUT MODEL_INDEX [EXTRA...]
  local style=$1 png=$2 i=$3
  shift 3
  local mesh=()
  [[ -n ${models[$i]} ]] && mesh=("${models[$i]}")
  "$P" render "${mesh[@]}" -s "$style" -o "$png" --size "${size:-$tile}" --samples 4 --up "${ups[$i]}" \
    --camera "${camera:-${cameras[$i]}}" -q "$@"
}

# Dynamic presets: which strip each gets (time frames or a turntable).
strip_kind() {
  case $1 in
    light-sweep) echo "time 0 1 2 3 4" ;;
    sunset) echo "time 0 2 4 6 8" ;;
    xtoon-depth | facing-rim) echo "turntable 0 60 120 180 240" ;;
    *) echo "" ;;
  esac
}

# Presets a docs page explains: the link after the description.
doc_link() {
  case $1 in
    comic-shadows) echo " ([shadows.md](shadows.md))" ;;
    comic | cel | ink) echo " ([lines.md](lines.md))" ;;
    *) echo "" ;;
  esac
}

names=()
descriptions=()
while IFS= read -r line; do
  name=${line%% *}
  name=${name#builtin:}
  desc=${line#builtin:"$name"}
  desc="${desc#"${desc%%[![:space:]]*}"}"
  names+=("$name")
  descriptions+=("$desc")
done < <("$P" presets)

echo "make-gallery: ${#names[@]} presets"
for n in "${names[@]}"; do
  style="builtin:$n"
  for i in 0 1 2; do
    render "$style" "$tmp/$n.$i.png" "$i"
  done
  montage "$tmp/$n.0.png" "$tmp/$n.1.png" "$tmp/$n.2.png" -tile 3x1 -geometry +0+0 "$out/$n.png"
  "$P" plot "$style" -o "$out/$n.profile.png" --size 360x120 -q
  read -r kind values <<<"$(strip_kind "$n")"
  if [[ -n ${kind:-} ]]; then
    frames=()
    for v in $values; do
      if [[ $kind == time ]]; then
        size=160x120 render "$style" "$tmp/$n.t$v.png" 0 --time "$v"
        frames+=(-label "t = $v s" "$tmp/$n.t$v.png")
      else
        camera="$v,15,auto" size=160x120 render "$style" "$tmp/$n.t$v.png" 2
        frames+=(-label "azimuth $v°" "$tmp/$n.t$v.png")
      fi
    done
    montage "${font[@]}" "${frames[@]}" -tile "$(wc -w <<<"$values")x1" -geometry +1+2 "$out/$n.strip.png"
  fi
  echo "  $n"
done

# Foreign assets (SPEC §4c): textures, vertex colours, several materials, each with the
# default style (its palette alone, as before) and the two styles of examples/assets that
# use the albedo.
asset_files=("$M/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb" "$M/Collada/duck.dae"
  "$M/OBJ/cube_with_vertexcolors.obj" "$M/OBJ/spider.obj")
asset_cameras=("30,25,auto" "-40,15,auto" "35,25,auto" "20,30,auto")
asset_styles=(default albedo-cel tinted-shadows)
for i in "${!asset_files[@]}"; do
  f=${asset_files[$i]}
  [[ -f $f ]] || { echo "make-gallery: $f missing (apt-get install assimp-testmodels)" >&2; exit 1; }
  a=$(basename "$f")
  row=()
  for st in "${asset_styles[@]}"; do
    st_file=builtin:$st
    [[ -f $root/examples/assets/$st.json ]] && st_file=$root/examples/assets/$st.json
    "$P" render "$f" -s "$st_file" -o "$tmp/asset.$a.$st.png" --size "$tile" --samples 4 \
      --camera "${asset_cameras[$i]}" -q
    row+=(-label "$st" "$tmp/asset.$a.$st.png")
  done
  montage "${font[@]}" "${row[@]}" -tile 3x1 -geometry +1+2 "$out/asset-${a%.*}.png"
done
echo "make-gallery: assets"

# The contact sheet: every preset on the built-in shapes, labelled.
sheet=()
for n in "${names[@]}"; do
  convert "$tmp/$n.0.png" -resize 200x150 "$tmp/$n.small.png"
  sheet+=(-label "$n" "$tmp/$n.small.png")
done
montage "${font[@]}" "${sheet[@]}" -tile 5x -geometry +2+2 -background '#ffffff' "$out/contact.png"

# The parameter pictures of docs/MODEL.md: the analytic sphere and torus (shade
# builtin:shapes), one parameter varied per row. A template layer, the varied key last.
model_row() {  # NAME KEY "VALUES" LAYER_JSON_WITHOUT_KEY  (base=#rrggbb model_row ...: another base)
  local name=$1 key=$2 values=$3 layer=$4
  local row=()
  for v in $values; do
    local label=${v//\"/}
    local s="$tmp/model.$name.$label.json" body
    if [[ $layer == *INTERP* ]]; then
      body=${layer//INTERP/$v}  # the value goes inside the ramp
    else
      body="$layer, \"$key\": $v"
    fi
    printf '{"primshade_style": 1, "base": "%s", "background": "#f4f1ea", "layers": [{%s}]}\n' \
      "${base:-#2d3550}" "$body" >"$s"
    "$P" shade builtin:shapes --size 200x112 -s "$s" -o "$tmp/model.$name.$label.png" -q
    row+=(-label "$key $label" "$tmp/model.$name.$label.png")
  done
  montage "${font[@]}" "${row[@]}" -tile "$(wc -w <<<"$values")x1" -geometry +2+2 "$modelOut/$name.png"
}
light='"light": {"direction": [0.45, 0.65, 0.6], "space": "view"}'
ramp='"ramp": {"stops": [{"pos": 0, "color": "#ffe6bd"}, {"pos": 1, "color": "#c0607a"}]}'
model_row cutoff cutoff "30 60 90 120 180" "$light, \"falloff\": 180, $ramp"
model_row falloff falloff "0 20 45 70 90" "$light, \"cutoff\": 90, $ramp"
model_row specularity specularity "0 0.5 0.8 1" "$light, \"cutoff\": 30, \"falloff\": 15, $ramp"
model_row extent extent "-40 -20 0 20 40" "$light, \"cutoff\": 60, \"falloff\": 30, $ramp"
model_row anisotropy anisotropy "-0.9 -0.5 0 0.5 0.9" \
  "$light, \"specularity\": 1, \"cutoff\": 25, \"falloff\": 12, $ramp"
model_row enhancement enhancement "-60 -30 0 30 60" "$light, \"cutoff\": 70, \"falloff\": 70, \"transition\": 3, $ramp"
model_row transition transition "0.3 1 3 10" "$light, \"cutoff\": 70, \"falloff\": 70, \"enhancement\": 50, $ramp"
model_row interpolation interpolation '"linear" "smooth" "constant"' \
  "$light, \"cutoff\": 180, \"falloff\": 180, \"ramp\": {\"stops\": [{\"pos\": 0, \"color\": \"#ffe6bd\"}, {\"pos\": 0.35, \"color\": \"#e08a6a\"}, {\"pos\": 0.6, \"color\": \"#5b3f6e\"}], \"domain\": \"full\", \"interpolation\": INTERP}"
base='#5a7ab0' model_row blend blend '"over" "add" "multiply" "screen" "lighten" "darken"' \
  "$light, \"cutoff\": 70, \"falloff\": 30, \"opacity\": 0.8, \"ramp\": {\"stops\": [{\"pos\": 0, \"color\": \"#f0a050\"}]}"
echo "make-gallery: model pictures"

# docs/gallery.md
{
  echo "# Gallery"
  echo
  echo "Every preset of \`styles/\` (\`primshade presets\`; use one with \`-s builtin:NAME\`) on the"
  echo "built-in shapes, Suzanne (\`BLEND/SuzanneSubdiv_252.blend\`) and the Collada duck"
  echo "(\`Collada/duck.dae\`) from Debian's \`assimp-testmodels\`, rendered ${tile} with"
  echo "\`--samples 4\`, with the intensity profile of each layer (\`primshade plot\`: the curve"
  echo "I(u) over u in [0°, 180°] on the colours of the layer's ramp, f in blue, c in red, the"
  echo "part beyond c washed out because the layer adds nothing there). Dynamic presets also show"
  echo "a strip of frames. Regenerate everything with \`tools/docs/make-gallery.sh\` after a build."
  echo
  echo "![Contact sheet](images/gallery/contact.png)"
  echo
  for idx in "${!names[@]}"; do
    n=${names[$idx]}
    echo "## $n"
    echo
    echo "${descriptions[$idx]}. \`styles/$n.json\`$(doc_link "$n")"
    echo
    echo "![$n on three models](images/gallery/$n.png)"
    echo
    if [[ -f $out/$n.strip.png ]]; then
      read -r kind _ <<<"$(strip_kind "$n")"
      if [[ $kind == time ]]; then
        echo "Over time (\`render --time T\`):"
      else
        echo "Turning the duck (\`render --camera AZ,15,auto\`):"
      fi
      echo
      echo "![$n frames](images/gallery/$n.strip.png)"
      echo
    fi
    echo "![$n profiles](images/gallery/$n.profile.png)"
    echo
  done
  echo "## Assets"
  echo
  echo "Models as they come (SPEC §4c): their materials' base colours and textures, vertex"
  echo "colours and several materials, from Debian's \`assimp-testmodels\`, each with"
  echo "\`builtin:default\` (a style without \`base\`/\`tint\`: its own palette alone, as before)"
  echo "and the two styles of \`examples/assets/\` that use the albedo: \`albedo-cel.json\`"
  echo "(\`\"base\": \"material\"\` and multiplied cel bands) and \`tinted-shadows.json\` (shadows"
  echo "and a highlight tinted by the albedo, \`\"tint\"\`)."
  echo
  for f in "${asset_files[@]}"; do
    a=$(basename "$f")
    echo "### $a"
    echo
    echo "\`${f#"$M/"}\`"
    echo
    echo "![$a with three styles](images/gallery/asset-${a%.*}.png)"
    echo
  done
  pending=("$root"/styles/pending/*.json)
  if [[ -e ${pending[0]} ]]; then
    echo "## Waiting for per-pixel drivers"
    echo
    echo "These presets drive parameters per pixel (\`depth\`, \`facing\`), which the shading"
    echo "engines do not evaluate yet; they validate and plot (per-pixel parameters at depth 0"
    echo "and facing 1) and move to \`styles/\` with their goldens when the engines do."
    echo
    for f in "${pending[@]}"; do
      n=$(basename "$f" .json)
      "$P" plot "$f" -o "$out/pending-$n.profile.png" --size 360x120 -q
      desc=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["description"])' "$f")
      echo "### $n"
      echo
      echo "$desc. \`styles/pending/$n.json\`"
      echo
      echo "![$n profiles](images/gallery/pending-$n.profile.png)"
      echo
    done
  fi
} >"$root/docs/gallery.md"
du -sh "$out" "$modelOut"
echo "make-gallery: wrote docs/gallery.md"
