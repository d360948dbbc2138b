#!/usr/bin/env bash
# GUI test of the editor's lines tab (run by CTest under xvfb-run, label "gui"): on a white
# sphere without lines, "add line set" makes the style dirty and draws its outline in the
# view (dark pixels appear, counted on screenshots); Ctrl+click on the width slider and
# typing 8 widens it (more dark pixels: about four times the 2 px outline's); Ctrl+S saves
# a file whose lines[0].width is 8. Driven with xdotool on a 1600x1000 window at the
# default layout's coordinates, --show lines.
#
#   editor_lines.sh EDITOR WORKDIR
set -euo pipefail
# shellcheck source=tests/gui/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
editor=$1
work=$2
enter_workdir "$work"

fail() { echo "editor_lines: $*" >&2; exit 1; }
trap 'echo "editor_lines: line $LINENO failed: $BASH_COMMAND" >&2' ERR

# The dark pixels (grey below 25%) of the view in a screenshot: right of the layer panel,
# below the view's toolbar, above the status line. The white sphere's shading is light grey.
dark() {
  convert "$1" -crop 1150x860+440+50 +repage -colorspace Gray -threshold 25% \
    -format "%[fx:round((1-mean)*w*h)]" info:
}
# shot NAME: the window's pixels once the view has settled.
shot() {
  sleep 2
  import -window "$wid" "$work/$1.png"
}

cat >lines.json <<'JSON'
{"primshade_style": 1, "base": "#ffffff", "background": "#ffffff",
 "layers": [{"light": {"direction": [0.3, 0.5, 0.8], "space": "view"}, "blend": "multiply",
   "ramp": {"stops": [{"pos": 0, "color": "#ffffff"}, {"pos": 0.6, "color": "#c0c8d0"}], "interpolation": "constant"}}]}
JSON

"$editor" builtin:sphere -s lines.json --show lines --size 1600x1000 --recovery "$work/recovery.json" \
  >"$work/editor.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
find_editor_window
title_is "lines.json - *" || fail "the window title is '$(title)'"
shot before
before=$(dark "$work/before.png")
((before < 200)) || fail "the view has $before dark pixels before any line set"

# "add line set": outlines, creases and borders, 2 px, black.
xdotool mousemove --window "$wid" 48 184
sleep 0.3
xdotool mousedown 1; sleep 0.4; xdotool mouseup 1
title_is "\* lines.json - *" || fail "add line set did not make the style dirty (title '$(title)')"
shot added
added=$(dark "$work/added.png")
# The sphere's outline: a circle of about 420 px radius, 2 px wide.
((added > before + 2000)) || fail "no lines in the view after add line set ($before -> $added dark pixels)"

# Ctrl+click the width slider (the set's fifth row), type 8, Enter.
xdotool mousemove --window "$wid" 146 358
sleep 0.3
xdotool keydown ctrl
sleep 0.3
xdotool mousedown 1; sleep 0.4; xdotool mouseup 1
sleep 0.3
xdotool keyup ctrl
sleep 0.5
xdotool type --delay 60 8
sleep 0.3
hold Return
shot wide
wide=$(dark "$work/wide.png")
((wide > 3 * added)) || fail "width 8 did not widen the lines ($added -> $wide dark pixels)"

xdotool mousemove --window "$wid" 900 500
hold ctrl s
title_is "lines.json - *" || fail "Ctrl+S did not save (title '$(title)')"
quit_editor
/usr/bin/python3 - "$work/lines.json" <<'PY'
import json, sys
sets = json.load(open(sys.argv[1]))["lines"]
assert len(sets) == 1, sets
assert sets[0]["width"] == 8, sets[0]
assert set(sets[0]["kinds"]) == {"silhouette", "crease", "border"}, sets[0]
PY
echo "editor_lines: ok ($before, $added, $wide dark pixels)"
