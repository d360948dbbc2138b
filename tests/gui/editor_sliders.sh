#!/usr/bin/env bash
# GUI test of the editor's value sliders (run by CTest under xvfb-run, label "gui"): a plain
# click on a parameter slider does not jump it to where the click lands (the style stays
# clean), and Ctrl+click types an exact value (saved and read back). Driven with
# xdotool on a 1600x1000 window at the default layout's coordinates: the default style's
# four layers, the profile tab of the bottom layer, its cut-off slider 230 pixels wide.
#
#   editor_sliders.sh EDITOR WORKDIR
set -euo pipefail
# shellcheck source=tests/gui/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
editor=$1
work=$2
enter_workdir "$work"

fail() { echo "editor_sliders: $*" >&2; exit 1; }

"$editor" builtin:sphere --select 0 --show profile --size 1600x1000 --recovery "$work/recovery.json" \
  >"$work/editor.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
find_editor_window
title_is "untitled - *" || fail "the window title is '$(xdotool getwindowname "$wid")'"
# A plain click near the left end of the cut-off slider (the key layer's c is 95°, past the
# middle): SliderScalar set c to about 20° there.
xdotool mousemove --window "$wid" 60 524
sleep 0.3
xdotool mousedown 1; sleep 0.4; xdotool mouseup 1
sleep 1
title_is "untitled - *" || fail "a plain click changed the slider (title '$(xdotool getwindowname "$wid")')"
# Ctrl+click: the slider becomes a text field with its value selected; type 45, Enter.
xdotool keydown ctrl
sleep 0.3
xdotool mousedown 1; sleep 0.4; xdotool mouseup 1
sleep 0.3
xdotool keyup ctrl
sleep 0.5
xdotool type --delay 60 45
sleep 0.3
hold Return
title_is "\* untitled - *" || fail "Ctrl+click and typing made no edit"
# Save as (the untitled style): clear the field (a held S may have been typed), type a name.
xdotool mousemove --window "$wid" 900 500
hold ctrl s
sleep 1
retype typed.json
hold Return
title_is "typed.json - *" || fail "Save as did not save (title '$(xdotool getwindowname "$wid")')"
quit_editor
/usr/bin/python3 - "$work/typed.json" <<'PY'
import json, sys
layer = json.load(open(sys.argv[1]))["layers"][0]
assert layer["cutoff"] == 45, layer["cutoff"]
PY
echo "editor_sliders: ok"
