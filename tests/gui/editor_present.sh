#!/usr/bin/env bash
# GUI test of presenting only the view (run by CTest under xvfb-run, label "gui"): on a
# software rasteriser under X11 a frame whose panels are those on screen puts only the
# view's boxes on screen (editor_ui::WindowPainter::presentRegions, GLX_MESA_copy_sub_buffer).
# The orbit benchmark takes that path in its frames, and after a zoom of the view the window on
# the X server (ImageMagick's import: the screen, not the back buffer) is the one that
# presenting every frame whole gives (PRIMSHADE_EDITOR_PRESENT_WHOLE=1), bit for bit.
#
#   editor_present.sh EDITOR WORKDIR
set -euo pipefail
# shellcheck source=tests/gui/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
editor=$1
work=$2
enter_workdir "$work"

fail() { echo "editor_present: $*" >&2; exit 1; }

"$editor" --benchmark orbit --benchmark-frames 10 --recovery "$work/recovery.json" >bench.log 2>&1 ||
  fail "the orbit benchmark failed: $(cat bench.log)"
grep -q "the view window presented alone in 10" bench.log ||
  fail "the orbit's frames were not presented in part: $(grep 'kept as pixels' bench.log || cat bench.log)"

# shot NAME [ENV...]: the window after the view zoomed in three wheel steps (the camera and
# the mesh's rectangle change, the panels stay: what ImGui sums, so the same camera however
# slowly the frames come), once the view is still.
shot() {
  local name=$1
  shift
  env "$@" "$editor" --size 1600x1000 --recovery "$work/recovery.json" >"$name.log" 2>&1 &
  pid=$!
  trap 'kill $pid 2>/dev/null || true' EXIT
  find_editor_window
  title_is "untitled - *" || fail "$name: the window title is '$(title)'"
  sleep 1
  xdotool mousemove --window "$wid" 1000 420
  sleep 0.5
  xdotool click --repeat 3 --delay 300 4
  # The window once it is still (two captures half a second apart agree; a slow build
  # draws the last, anti-aliased frame later).
  local i
  for i in $(seq 20); do
    sleep 0.5
    import -window "$wid" "$name.png"
    sleep 0.5
    import -window "$wid" "${name}_again.png"
    (($(pixels_apart "$name.png" "${name}_again.png" 0) == 0)) && break
  done
  ((i < 20)) || fail "$name: the window never stood still"
  quit_editor "$name: "
}
shot part PRIMSHADE_EDITOR_PRESENT_WHOLE=0
shot whole PRIMSHADE_EDITOR_PRESENT_WHOLE=1
differ=$(pixels_apart part.png whole.png 0)
((differ == 0)) || fail "$differ pixels of the window differ from presenting every frame whole"
echo "editor_present: passed"
