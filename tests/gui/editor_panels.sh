#!/usr/bin/env bash
# GUI test of the editor's window painting (run by CTest under xvfb-run, label "gui"): the
# panels kept as pixels while only the view changes (editor_ui::WindowPainter) give the
# window that drawing them every frame gives (PRIMSHADE_EDITOR_REDRAW_PANELS=1), but for a
# few anti-aliased edge pixels one level apart,
# in frames where they were kept: the timeline playing, a still view with panels shown; and
# where they are not: an animated style's changing values, a floating window over the view.
#
#   editor_panels.sh EDITOR STYLE WORKDIR
set -euo pipefail
# shellcheck source=tests/gui/lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
editor=$1
style=$2
work=$3
enter_workdir "$work"

fail() { echo "editor_panels: $*" >&2; exit 1; }

# same NAME MIN_KEPT ARGS...: one screenshot with the panels kept, one with them redrawn;
# the windows must agree (above), and the first must have kept them in at least MIN_KEPT frames.
same() {
  local name=$1 min=$2
  shift 2
  "$editor" --size 1600x1000 --recovery "$work/recovery.json" --screenshot "$name.png" "$@" \
    >"$name.log" 2>&1 || fail "$name: $* failed: $(cat "$name.log")"
  PRIMSHADE_EDITOR_REDRAW_PANELS=1 "$editor" --size 1600x1000 --recovery "$work/recovery.json" \
    --screenshot "${name}_redrawn.png" "$@" >"${name}_redrawn.log" 2>&1 || fail "$name (redrawn) failed"
  local kept
  kept=$(sed -n 's/.*the panels kept as pixels in \([0-9]*\).*/\1/p' "$name.log")
  [[ -n $kept ]] || fail "$name: no 'kept as pixels' line: $(cat "$name.log")"
  ((kept >= min)) || fail "$name: the panels were kept in $kept frames, expected at least $min"
  grep -q "kept as pixels in 0" "${name}_redrawn.log" || fail "$name: PRIMSHADE_EDITOR_REDRAW_PANELS=1 kept them"
  # Bit for bit but at anti-aliased edges through a pixel's centre, which llvmpipe may fill
  # the other way in a texture than in the window (window.hpp): one level at a few pixels.
  local differ near
  differ=$(pixels_apart "$name.png" "${name}_redrawn.png" 0)
  near=$(pixels_apart "$name.png" "${name}_redrawn.png" 0.5%)
  ((near == 0)) || fail "$name: $near pixels differ by more than one level when the panels are kept as pixels"
  ((differ <= 100)) || fail "$name: $differ pixels differ when the panels are kept as pixels (at most 100)"
  echo "editor_panels: $name: the panels kept in $kept frames; $differ pixels one level apart"
}

same playing 4 builtin:sphere --fps 10 --play --frames 8
# An animated style's panels show its values changing: drawn every frame.
same animated 0 builtin:sphere -s "$style" --fps 10 --play --frames 8
same still 3 --show lines --frames 6
same camera 0 builtin:sphere --show camera --frames 6
echo "editor_panels: passed"
