#!/usr/bin/env bash
# GUI test of primshade-editor's timeline (run by CTest under xvfb-run, label "gui"):
# 1. `--play --fps 10 --frames 8 --screenshot` plays 8 timeline frames on an animated style
#    (one per drawn frame): the view then shows exactly what `--time 0.8` shows, and not what
#    time 0 shows;
# 2. in a live window, Space plays and pauses: the view moved on; paused, the editor uses
#    (almost) no CPU (nothing is redrawn while nothing changes).
#
#   editor_play.sh EDITOR STYLE WORKDIR
set -euo pipefail
editor=$1
style=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"
export XDG_CONFIG_HOME=$work/config

fail() { echo "editor_play: $*" >&2; exit 1; }

# The view's pixels of a 1600x1000 screenshot (right of the 430 px layer panel, below the
# menu bar, above the status line and the timeline).
view() { convert "$1" -crop 1100x860+440+30 +repage "$2"; }
# Pixels that differ by more than 2% (the view's GLSL and C++ paths may round a channel
# one step apart); "differ" means more than 1000 of them.
changed() { compare -fuzz 2% -metric AE "$1" "$2" null: 2>&1 || true; }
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
xdotool search --sync --name "primshade editor" >/dev/null
wid=$(xdotool search --name "primshade editor" | head -n1)
for _ in $(seq 300); do
  [[ $(xdotool getwindowname "$wid" 2>/dev/null) == *.json* ]] && break
  sleep 0.1
done
hold() {
  local k
  for k in "$@"; do xdotool keydown "$k"; done
  sleep 0.4
  for k in "$@"; do xdotool keyup "$k"; done
}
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
hold ctrl q
for i in $(seq 300); do
  kill -0 $pid 2>/dev/null || break
  ((i % 100 == 0)) && hold ctrl q
  sleep 0.1
done
kill -0 $pid 2>/dev/null && fail "the editor did not quit on Ctrl+Q"
wait $pid || fail "the editor exited with status $?"
trap - EXIT
echo "editor_play: ok"
