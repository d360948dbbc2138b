# What the GUI tests share (sourced by tests/gui/editor_*.sh): the editor's window, its
# title, and key presses, with xdotool on the virtual X server xvfb-run started.

# enter_workdir DIR: starts DIR afresh, makes it the current folder and the editor's
# settings folder (XDG_CONFIG_HOME), so no test reads or writes the user's settings.
enter_workdir() {
  rm -rf "$1"
  mkdir -p "$1"
  cd "$1"
  export XDG_CONFIG_HOME=$1/config
}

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

# retype TEXT: replaces the focused text field's contents with TEXT (End, a held
# BackSpace, then typed: a held key may also arrive as a character in the field).
retype() {
  xdotool key End
  sleep 0.3
  xdotool keydown BackSpace
  sleep 3
  xdotool keyup BackSpace
  sleep 0.3
  xdotool type --delay 40 "$1"
  sleep 0.3
}

# quit_editor [PREFIX]: Ctrl+Q (again every 10 s if a press was lost), then waits for the
# editor ($pid) to exit with status 0, or fails (the script's `fail`) with PREFIX before the
# reason; drops the EXIT trap that would kill it.
quit_editor() {
  local prefix=${1:-} i
  hold ctrl q
  for i in $(seq 300); do
    kill -0 "$pid" 2>/dev/null || break
    ((i % 100 == 0)) && hold ctrl q
    sleep 0.1
  done
  kill -0 "$pid" 2>/dev/null && fail "${prefix}the editor did not quit on Ctrl+Q"
  wait "$pid" || fail "${prefix}the editor exited with status $?"
  trap - EXIT
}

# pixels_apart A B FUZZ: how many pixels of the images A and B differ by more than FUZZ
# (ImageMagick's compare, e.g. 2% or 0), as an integer; 999999999 when compare fails.
pixels_apart() {
  local n
  n=$(compare -fuzz "$3" -metric AE "$1" "$2" null: 2>&1 || true)
  # ImageMagick may print the count as %g (1.2e+06): an integer for the shell.
  awk -v n="$n" 'BEGIN { if (n ~ /^[0-9.e+]+$/) printf "%d\n", n + 0; else { print "compare: " n > "/dev/stderr"; print 999999999 } }'
}
