#!/usr/bin/env bash
# GUI test of File > Import MatCap (run by CTest under xvfb-run, label "gui"): a MatCap baked
# from the plastic preset (`primshade bake matcap`) is imported with Ctrl+M (the menu's
# shortcut): the dialog takes its path, the fit runs in the background with a progress bar
# while the window keeps drawing (two screenshots of the bar a moment apart differ), the
# result opens as an unsaved untitled style, Save as writes it, and that style reproduces
# the MatCap. A second import cancelled with Escape changes nothing. Screenshots stay in
# WORKDIR (progress.png, imported.png) to look at.
#
#   editor_matcap.sh EDITOR PRIMSHADE WORKDIR
set -euo pipefail
# shellcheck source=tests/gui/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
editor=$1
primshade=$2
work=$3
enter_workdir "$work"

fail() { echo "editor_matcap: $*" >&2; exit 1; }

"$primshade" bake matcap builtin:plastic -o "$work/plastic.png" --size 256 >/dev/null 2>&1 ||
  fail "bake matcap failed"
"$editor" builtin:sphere --size 1600x1000 --recovery "$work/recovery.json" >"$work/editor.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
find_editor_window
title_is "untitled - *" || fail "the window title is '$(title)'"

# Ctrl+M opens the dialog with its path field focused. As in the other scripts, a held key
# may also arrive as a character there: clear the field (End, a held BackSpace), then type.
open_import() {
  xdotool mousemove --window "$wid" 900 500
  hold ctrl m
  sleep 1
  xdotool key End
  sleep 0.3
  xdotool keydown BackSpace
  sleep 3
  xdotool keyup BackSpace
  sleep 0.3
  xdotool type --delay 30 "$work/plastic.png"
  sleep 0.3
}
# The modal dialogs sit at the window's centre, a third of the way down.
dialog_crop() { convert "$1" -crop 700x160+450+250 +repage "$2"; }

open_import
hold Return
# The fit runs: the window keeps drawing its progress bar (the percentage and the stage move).
sleep 0.6
import -window "$wid" "$work/progress.png"
sleep 1.2
import -window "$wid" "$work/progress2.png"
if title_is "untitled - *" 1; then
  dialog_crop progress.png bar1.png
  dialog_crop progress2.png bar2.png
  n=$(compare -metric AE bar1.png bar2.png null: 2>&1 || true)
  [[ $n =~ ^[0-9.e+]+$ ]] || fail "compare: $n"
  awk -v n="$n" 'BEGIN { exit !(n + 0 > 20) }' || fail "the progress bar did not move while the fit ran ($n pixels)"
else
  echo "editor_matcap: the fit ended within 1.8 s; the progress bar was not compared"
fi
title_is "\* untitled - *" 900 || fail "the fit never opened (title '$(title)'; $(cat "$work/editor.log"))"
sleep 1
import -window "$wid" "$work/imported.png"
hold ctrl s
sleep 1
retype fitted.json
hold Return
title_is "fitted.json - *" || fail "Save as did not save (title '$(title)')"
cp fitted.json fitted_before_cancel.json

# A second import, cancelled at once: the document stays as it was (clean, the same file).
open_import
xdotool key Return
sleep 0.2
hold Escape
sleep 2
title_is "fitted.json - *" 30 || fail "a cancelled import changed the document (title '$(title)')"
quit_editor
cmp -s fitted.json fitted_before_cancel.json || fail "fitted.json changed"
/usr/bin/python3 - "$work/fitted.json" <<'PY'
import json, sys
style = json.load(open(sys.argv[1]))
assert style["name"] == "plastic (fitted MatCap)", style["name"]
assert 1 <= len(style["layers"]) <= 6, len(style["layers"])
for layer in style["layers"]:
    assert "moves with the" in layer["description"], layer
    assert layer["light"]["space"] == "view", layer["light"]
PY
# The saved style reproduces the MatCap: baked again, it is within 2% mean absolute error
# (the fit's own bar is mean ΔE_OK <= 1).
"$primshade" bake matcap fitted.json -o back.png --size 256 >/dev/null 2>&1 || fail "bake of fitted.json failed"
mae=$(compare -metric MAE plastic.png back.png null: 2>&1 | sed -E 's/.*\((.*)\)/\1/' || true)
awk -v e="$mae" 'BEGIN { exit !(e + 0 < 0.02) }' || fail "the imported style does not reproduce the MatCap (MAE $mae)"
echo "editor_matcap: ok (MAE $mae)"
