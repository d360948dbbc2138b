# What the GUI tests share (sourced by tests/gui/editor_*.sh): the editor's window, its
# title, and key presses, with xdotool on the virtual X server xvfb-run started.

# Waits for the editor's window to be mapped and sets wid to it.
find_editor_window() {
  xdotool search --sync --name "primshade editor" >/dev/null
  wid=$(xdotool search --name "primshade editor" | head -n1)
}

# title_is PATTERN [TENTHS]: waits up to TENTHS tenths of a second (default 100) for the
# window title to match the glob PATTERN; false when it never does.
title_is() {
  local tries=${2:-100}
  for _ in $(seq "$tries"); do
    [[ $(xdotool getwindowname "$wid" 2>/dev/null) == $1 ]] && return 0
    sleep 0.1
  done
  return 1
}
title() { xdotool getwindowname "$wid"; }

# hold KEY...: presses the keys together for 0.4 s (a chord such as ctrl z), then lets go.
hold() {
  local k
  for k in "$@"; do xdotool keydown "$k"; done
  sleep 0.4
  for k in "$@"; do xdotool keyup "$k"; done
}
