#!/usr/bin/env bash
# GUI test of drags as undo transactions (run by CTest under xvfb-run, label "gui"): a drag
# of the cut-off slider is one undo step (Ctrl+Z makes the style clean again), Escape
# during a drag puts the value back and records nothing (the earlier drag is still there to
# redo with Ctrl+Shift+Z), and the redone value is what Save as writes. Driven with xdotool
# on a 1600x1000 window at the default layout's coordinates, as editor_sliders.sh: the
# default style's four layers, the profile tab of the bottom layer (c = 95°), its cut-off
# slider 230 pixels wide.
#
#   editor_drag.sh EDITOR WORKDIR
set -euo pipefail
# shellcheck source=tests/gui/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
editor=$1
work=$2
enter_workdir "$work"

fail() { echo "editor_drag: $*" >&2; exit 1; }

"$editor" builtin:sphere --select 0 --show profile --size 1600x1000 --recovery "$work/recovery.json" \
  >"$work/editor.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
find_editor_window
# Press on the cut-off slider and move right 100 pixels in steps (c: 95° to about 173°).
press_and_drag() {
  xdotool mousemove --window "$wid" 40 524
  sleep 0.3
  xdotool mousedown 1
  sleep 0.6
  for x in $(seq 50 10 140); do
    xdotool mousemove --window "$wid" "$x" 524
    sleep 0.12
  done
  sleep 0.5
}
title_is "untitled - *" || fail "the window title is '$(title)'"
press_and_drag
xdotool mouseup 1
title_is "\* untitled - *" || fail "the drag made no edit (title '$(title)')"
hold ctrl z
title_is "untitled - *" || fail "Ctrl+Z did not undo the whole drag (title '$(title)')"
# Escape while the slider is held: the value goes back at once, before the button is up.
press_and_drag
title_is "\* untitled - *" || fail "the second drag made no live edit (title '$(title)')"
hold Escape
title_is "untitled - *" || fail "Escape did not cancel the drag (title '$(title)')"
xdotool mouseup 1
sleep 0.5
title_is "untitled - *" || fail "letting go after Escape made an edit (title '$(title)')"
# The cancelled drag recorded nothing: the first drag is still the one to redo.
hold ctrl shift z
title_is "\* untitled - *" || fail "Ctrl+Shift+Z did not redo the first drag (title '$(title)')"
xdotool mousemove --window "$wid" 900 500
hold ctrl s
sleep 1
retype drag.json
hold Return
title_is "drag.json - *" || fail "Save as did not save (title '$(title)')"
quit_editor
/usr/bin/python3 - "$work/drag.json" <<'PY'
import json, sys
layer = json.load(open(sys.argv[1]))["layers"][0]
# 100 pixels of a 230-pixel slider over 0.01°..180°: about +78° from 95° (less when the
# loaded VM's frames lag the motion: 126° was seen), the first drag's value, not the 95°
# the cancelled one went back to.
assert 100 < layer["cutoff"] <= 180, layer["cutoff"]
PY
echo "editor_drag: ok"
