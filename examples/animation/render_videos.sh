#!/usr/bin/env bash
# Renders the three animation examples as short videos (320x240, 2 s at 24 fps) from the
# CLI, on the skinned arm of assimp-testmodels (FBX/huesitos.fbx, 9 bones):
#   light_sweep.mp4        a world light circling the model (time-driven azimuth)
#   view_rim.mp4           a view-space rim light under a turntable camera
#   depth_abstraction.mp4  X-Toon-like depth abstraction (depth-driven fall-off and opacity)
#                          under a slower turntable
# docs/animation.md shows four frames of each.
#
#   examples/animation/render_videos.sh [OUTDIR] [PRIMSHADE]
# OUTDIR defaults to out/animation, PRIMSHADE to build/apps/cli/primshade.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
out=${1:-$root/out/animation}
primshade=${2:-$root/build/apps/cli/primshade}
model=/usr/share/assimp/models/FBX/huesitos.fbx
mkdir -p "$out"
common=("$model" --size 320x240 --camera 30,20,2.8 --frames 0:47 --fps 24)

"$primshade" render "${common[@]}" -s "$here/light_sweep.json" -o "$out/light_sweep.mp4"
"$primshade" render "${common[@]}" -s "$here/view_rim.json" --turntable 2 -o "$out/view_rim.mp4"
"$primshade" render "${common[@]}" -s "$here/depth_abstraction.json" --turntable 4 -o "$out/depth_abstraction.mp4"
echo "videos in $out"
