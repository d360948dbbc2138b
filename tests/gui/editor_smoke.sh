#!/usr/bin/env bash
# GUI smoke test of primshade-editor (run by CTest under xvfb-run, label "gui"):
# open a mesh, add a layer with a click, snap its light on the model (the light tab's
# "snap", then a click on the model), save with the keyboard, quit, reopen the saved
# style and compare it with what was edited. Driven with xdotool on a 1600x1000 window
# (the coordinates are the default layout's: the panel 430 pixels wide, the view beside it).
#
#   editor_smoke.sh EDITOR MESH WORKDIR
set -euo pipefail
# shellcheck source=tests/gui/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
editor=$1
mesh=$2
work=$3
enter_workdir "$work"

fail() { echo "editor_smoke: $*" >&2; exit 1; }

"$editor" "$mesh" --size 1600x1000 --show light --recovery "$work/recovery.json" >"$work/editor.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
find_editor_window
# wait_title PATTERN: until the window title matches (the editor draws slowly on a loaded machine).
wait_title() { title_is "$1" 300 || fail "the window title never matched '$1' (it is '$(xdotool getwindowname "$wid")')"; }
# hold KEYS...: press the keys, hold them over a few editor frames, release them. Dear ImGui
# 1.86 reads key state once per frame, so a press and release inside one frame (what
# `xdotool key` sends) can be missed on a busy machine.
wait_title "untitled - *"
# The "add" button of the layer panel (top left, below the menu bar): the style is then dirty.
xdotool mousemove --window "$wid" 24 55 mousedown 1; sleep 0.4; xdotool mouseup 1
wait_title "\* untitled - *"
# Snap: the light tab is in front (--show light); its "snap" button, then a click on the
# model in the middle of the view. The new layer's light turns to the normal there.
xdotool mousemove --window "$wid" 26 469 mousedown 1; sleep 0.4; xdotool mouseup 1
sleep 0.5
xdotool mousemove --window "$wid" 1002 438 mousedown 1; sleep 0.4; xdotool mouseup 1
sleep 0.5
# Save: Ctrl+S opens the "Save style as" dialog with its path field focused. Under some
# X setups xdotool's Ctrl is not in the X modifier state, so the held S also arrives as a
# character in that field: clear it (End, a held BackSpace), type the name (characters are
# queued, not polled), Enter confirms.
xdotool mousemove --window "$wid" 900 500
hold ctrl s
sleep 1
# BackSpace is held (Dear ImGui repeats it per frame), so slow frames cannot lose presses.
xdotool key End
sleep 0.5
xdotool keydown BackSpace
sleep 3
xdotool keyup BackSpace
sleep 0.5
xdotool type --delay 40 style.json
sleep 0.5
hold Return
wait_title "style.json - *"
[[ -f $work/style.json ]] || fail "style.json was not saved ($(cat "$work/editor.log"))"
quit_editor

# The saved style: the default preset's layers plus the added one, on top of the selected.
/usr/bin/python3 - "$work/style.json" <<'PY'
import json, sys
style = json.load(open(sys.argv[1]))
names = [l["name"] for l in style["layers"]]
assert len(names) == 5, names
assert "layer 5" in names, names
# The snapped light (α = 0: the normal at the point clicked, in world space): not the new
# layer's default (0, 0, 1), unit length, and facing the camera (azimuth 30°, elevation 20°).
import math
layer = style["layers"][names.index("layer 5")]
light = layer["light"]
d = light["direction"]
assert isinstance(d, list) and len(d) == 3, light
assert abs(math.sqrt(sum(x * x for x in d)) - 1) < 1e-6, d
assert max(abs(d[0]), abs(d[1]), abs(d[2] - 1)) > 0.05, ("not snapped", d)
az, el = math.radians(30), math.radians(20)
eye = (math.cos(el) * math.sin(az), math.sin(el), math.cos(el) * math.cos(az))
assert sum(a * b for a, b in zip(d, eye)) > 0.2, ("the snapped normal faces away from the camera", d)
assert "anchor" not in light, light  # snap, not auto snap
PY
[[ ! -e $work/recovery.json ]] || fail "the recovery file is left after a clean quit"

# Reopen it: the screenshot shows it and the editor reports no error.
"$editor" "$mesh" -s "$work/style.json" --screenshot "$work/reopened.png" --frames 3 \
  --recovery "$work/recovery.json" >"$work/reopen.log" 2>&1 || fail "reopen failed: $(cat "$work/reopen.log")"
grep -q "opened $work/style.json" "$work/reopen.log" || fail "reopen: $(cat "$work/reopen.log")"
[[ -s $work/reopened.png ]] || fail "no screenshot"
echo "editor_smoke: ok"
