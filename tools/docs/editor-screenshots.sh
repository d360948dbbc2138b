#!/usr/bin/env bash
# Retakes the screenshots of docs/editor.md: the panels (--screenshot) and the "first
# session" walkthrough (the editor driven with xdotool, the screen grabbed with ImageMagick).
# Needs a build (build/apps/editor/primshade-editor), xvfb-run, xdotool, ImageMagick and
# Debian's assimp-testmodels (the Collada duck). Look at every image afterwards.
#
#   tools/docs/editor-screenshots.sh [EDITOR]
#
# Run it under a virtual screen of the default window's size:
#   xvfb-run -a -s '-screen 0 1600x1000x24' tools/docs/editor-screenshots.sh
# The walkthrough's clicks are at the default layout's coordinates (a 1600x1000 window,
# the panel 430 pixels wide; the duck's materials section above the layers, 96 pixels):
# a change of the layout moves them.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$(pwd)
E=${1:-$root/build/apps/editor/primshade-editor}
D=/usr/share/assimp/models/Collada/duck.dae
out=$root/docs/images/editor
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export XDG_CONFIG_HOME=$work/config
cd "$work"
# 8-bit palette PNGs, metadata stripped: a few hundred KB per full window at most.
small() {
  local args=("$@")
  local dst=${args[-1]}
  unset 'args[-1]'
  convert "${args[@]}" -colors 256 -strip "PNG8:$dst"
}
shot() {
  local name=$1
  shift
  "$E" "$@" --screenshot "$work/$name" --frames 5 --recovery "$work/rec.json" >/dev/null 2>&1
}

# The panels.
shot overview.png
shot profile.png --select 0 --show profile
shot color.png --select 0 --show color
shot light.png --select 3 --show light
shot help.png "$D" --show help --show shape
shot badf.png --select 3 --show badf
shot badf-fs.png --select 3 --show badf-fs
shot draw-opt.png "$D" --select 2 --show wireframe
shot sci-k.png "$D" --show sci-k
shot sci-u.png "$D" --select 0 --show sci-u
# The animation panels: sunset.json at 2 s with the curve editor, its keyed colour
# profile at the first key; pins of two anchored lights (one behind the sphere).
shot timeline.png -s "$root/styles/sunset.json" --select 0 --time 2 --show curves
shot color-keyed.png -s "$root/styles/sunset.json" --select 0 --time 0 --show color
/usr/bin/python3 - "$root/styles/default.json" "$work/anch.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
s["layers"][1]["light"]["anchor"] = {"point": [0.5, 0.5, 0.707]}   # shape accent: in front
s["layers"][3]["light"]["anchor"] = {"point": [-0.3, 0.55, -0.78]}  # highlight: behind the sphere
json.dump(s, open(sys.argv[2], "w"), indent=2)
PY
# The lines tab (comic's ink lines on the duck); the light tab of a layer that casts shadows.
shot lines.png "$D" -s builtin:comic --select 0 --show lines
shot light-shadows.png "$D" -s builtin:comic-shadows --select 1 --show light
shot pins.png builtin:sphere -s "$work/anch.json" --select 1 --show light --show no-gizmos
small timeline.png "$out/timeline.png"
small color-keyed.png "$out/color-keyed.png"
small pins.png "$out/pins.png"
small overview.png -resize 1200x "$out/overview.png"
small overview.png -crop 430x250+0+0 +repage "$out/layers.png"
small profile.png -crop 430x680+0+0 +repage "$out/profile.png"
small color.png -crop 430x650+0+0 +repage "$out/color.png"
small light.png -crop 430x560+0+0 +repage "$out/light.png"
small lines.png -resize 1200x "$out/lines.png"
small light-shadows.png -resize 1200x "$out/light-shadows.png"
small help.png -resize 1200x "$out/help.png"
small badf.png -crop 1170x620+430+20 +repage -resize 1000x "$out/badf.png"
small badf-fs.png -resize 1200x "$out/badf-fs.png"
small draw-opt.png -crop 820x740+640+60 +repage -resize 80% "$out/draw-opt.png"
small sci-k.png -crop 1170x922+430+20 +repage -resize 70% "$out/sci-k.png"
small sci-u.png -crop 1170x922+430+20 +repage -resize 70% "$out/sci-u.png"

# The walkthrough: a three-layer comic look on the duck, saved, reopened, exported.
click() { xdotool mousemove --window "$wid" "$1" "$2"; sleep 0.3; xdotool mousedown 1; sleep 0.6; xdotool mouseup 1; sleep 1.5; }
hold() { local k; for k in "$@"; do xdotool keydown "$k"; done; sleep 0.4; for k in "$@"; do xdotool keyup "$k"; done; sleep 0.8; }
# Shorter than ImGui's key repeat delay (0.275 s): a held Delete deleted two layers.
tap() { xdotool keydown "$1"; sleep 0.2; xdotool keyup "$1"; sleep 0.8; }
grab() { xdotool mousemove --window "$wid" "${2:-1590}" "${3:-700}"; sleep 1.2; import -window root "$work/$1"; }
# Started: the window found, then 5 s for its first frames (on a loaded machine a grab
# came before the menu bar and the tabs were laid out).
start() { "$E" "$@" --recovery "$work/rec.json" >>"$work/log.txt" 2>&1 & pid=$!; xdotool search --sync --name "primshade editor" >/dev/null; sleep 5; wid=$(xdotool search --name "primshade editor" | head -n1); }
# Clear a text field and type (BackSpace held: Dear ImGui repeats it per frame).
retype() { xdotool key End; sleep 0.5; xdotool keydown BackSpace; sleep 3; xdotool keyup BackSpace; sleep 0.5; xdotool type --delay 40 "$1"; sleep 0.3; }
start "$D"
grab 01-open.png
click 115 264  # shape accent
tap Delete     # three layers: key, cool rim, highlight; cool rim selected
grab 02-three-layers.png
# The rim: its fall-off handle (blue) dragged onto the cut-off (red): a hard edge.
xdotool mousemove --window "$wid" 150 412 mousedown 1; sleep 0.3
for x in 156 162 168 174 180 183; do xdotool mousemove --window "$wid" $x 412; sleep 0.15; done
sleep 0.3; xdotool mouseup 1; sleep 0.8
grab 03-hard-rim.png
click 115 213   # highlight
click 124 324   # the light tab
click 26 497    # snap
click 1090 262  # on the duck's forehead
grab 04-snapped-highlight.png
xdotool mousemove --window "$wid" 900 600
hold ctrl s
sleep 0.5
retype comic.json
grab 05-save-as.png 900 600
hold Return
grab 06-saved.png
hold ctrl q
sleep 2
if kill -0 "$pid" 2>/dev/null; then echo "editor-screenshots: the editor did not quit" >&2; kill "$pid"; exit 1; fi
start "$D" -s comic.json
grab 07-reopened.png
hold ctrl e
sleep 0.5
retype comic.png  # a held E can type into the focused field
grab 08-export.png 900 600
hold Return
sleep 3
grab 09-exported.png
hold ctrl q
sleep 2
kill "$pid" 2>/dev/null || true
# A depth-driven opacity in the curve editor, the cursor on the model (its depth there is
# the red line).
start -s "$root/styles/xtoon-depth.json" --select 1 --show curves
xdotool mousemove --window "$wid" 1260 420
sleep 2
grab curves-depth.png 1270 430
small curves-depth.png "$out/curves-depth.png"
hold ctrl q
sleep 2
kill "$pid" 2>/dev/null || true
mkdir -p "$out/walkthrough"
for f in 0*.png; do small "$f" -resize 800x "$out/walkthrough/$f"; done
small 04-snapped-highlight.png -crop 520x380+840+110 +repage "$out/walkthrough/04b-highlight-closeup.png"
small comic.png -resize 960x "$out/walkthrough/10-comic.png"
du -sh "$out"
