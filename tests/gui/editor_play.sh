#!/usr/bin/env bash
# GUI test of primshade-editor's timeline (run by CTest under xvfb-run, label "gui"):
# 1. `--play --fps 10 --frames 8 --screenshot` plays 8 timeline frames on an animated style
#    (one per drawn frame): the view then shows exactly what `--time 0.8` shows, and not what
#    time 0 shows;
# 2. in a live window, Space plays and pauses: the view moved on; paused, the editor uses
#    (almost) no CPU (nothing is redrawn while nothing changes);
# 3. a key button, the frame slider and a keyed slider make the keys the saved file has.
#
#   editor_play.sh EDITOR STYLE WORKDIR
set -euo pipefail
# shellcheck source=tests/gui/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
editor=$1
style=$2
work=$3
enter_workdir "$work"

fail() { echo "editor_play: $*" >&2; exit 1; }
trap 'echo "editor_play: line $LINENO failed: $BASH_COMMAND" >&2' ERR

# The view's pixels of a 1600x1000 screenshot (right of the 430 px layer panel, below the
# menu bar, above the status line and the timeline).
view() { convert "$1" -crop 1100x860+440+30 +repage "$2"; }
# Pixels that differ by more than 2% (the view's GLSL and C++ paths may round a channel
# one step apart); "differ" means more than 1000 of them.
changed() { pixels_apart "$1" "$2" 2%; }
differ() { (($(changed "$1" "$2") > 1000)); }

shot() {
  local out=$1
  shift
  "$editor" builtin:sphere -s "$style" --size 1600x1000 --fps 10 --recovery "$work/recovery.json" \
    --screenshot "$out" "$@" >"$out.log" 2>&1 || fail "$* failed: $(cat "$out.log")"
  grep -q "opened $style" "$out.log" || fail "$*: $(cat "$out.log")"
  ! grep -qi "error" "$out.log" || fail "$*: $(cat "$out.log")"
}
shot played.png --play --frames 8
shot at08.png --time 0.8 --frames 8
shot at0.png --time 0 --frames 8
view played.png played_view.png
view at08.png at08_view.png
view at0.png at0_view.png
[[ $(changed played_view.png at08_view.png) == 0 ]] || fail "8 frames played at 10 fps do not show the view at 0.8 s"
differ played_view.png at0_view.png || fail "the view at 0.8 s is the view at 0 s: the style did not animate"

# Live: Space plays, Space pauses.
"$editor" builtin:sphere -s "$style" --size 1600x1000 --recovery "$work/recovery.json" >"$work/live.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
find_editor_window
title_is "*.json*" 300 || true
sleep 1
xdotool mousemove --window "$wid" 1000 400
import -window "$wid" before.png
hold space
sleep 2
hold space
sleep 1
import -window "$wid" paused.png
view before.png before_view.png
view paused.png paused_view.png
differ before_view.png paused_view.png || fail "Space did not play the timeline (the view did not change)"
# Paused and idle: CPU time (utime + stime, clock ticks) over 3 s stays small.
cpu() { awk '{print $14 + $15}' "/proc/$pid/stat"; }
c0=$(cpu)
sleep 3
c1=$(cpu)
ticks=$(getconf CLK_TCK)
((c1 - c0 < ticks / 2)) || fail "paused, the editor used $((c1 - c0)) clock ticks of CPU in 3 s (redrawing while idle?)"
quit_editor

# Keys: on a copy of the style, the specularity's key button at frame 0 (a constant: it
# becomes a time curve with a key at 0 s), a click in the middle of the frame slider
# (about 2 s), a drag of the specularity slider (a key there), Ctrl+S, Ctrl+Q.
cp "$style" "$work/keys.json"
"$editor" builtin:sphere -s "$work/keys.json" --select 0 --size 1600x1000 --recovery "$work/recovery.json" \
  >"$work/keys.log" 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
find_editor_window
title_is "keys.json - *" || fail "keys: the window title is '$(xdotool getwindowname "$wid")'"
click() { xdotool mousemove --window "$wid" "$1" "$2"; sleep 0.3; xdotool mousedown 1; sleep 0.4; xdotool mouseup 1; sleep 0.5; }
xdotool mousemove --window "$wid" 800 400
sleep 0.5
click 16 440  # the diamond of α specularity (profile tab)
title_is "\* keys.json - *" || fail "keys: the key button made no edit"
click 890 978  # the frame slider
xdotool mousemove --window "$wid" 60 440
sleep 0.3
xdotool mousedown 1
sleep 0.3
for x in 80 100 120 140 160 180; do
  xdotool mousemove --window "$wid" $x 440
  sleep 0.2
done
xdotool mouseup 1
sleep 0.5
for _ in 1 2 3; do
  hold ctrl s
  title_is "keys.json - *" && break
done
title_is "keys.json - *" || fail "keys: Ctrl+S did not save"
quit_editor "keys: "
/usr/bin/python3 - "$work/keys.json" <<'PY'
import json, sys
spec = json.load(open(sys.argv[1]))["layers"][0]["specularity"]
assert isinstance(spec, dict) and spec["driver"] == "time", spec
keys = spec["keys"]
assert len(keys) == 2, keys
assert keys[0] == [0, 0], keys  # the key at frame 0 with the value it had
assert 1.5 <= keys[1][0] <= 2.5 and keys[1][1] > 0.2, keys  # the slider's key at the scrubbed time
PY
echo "editor_play: ok"
