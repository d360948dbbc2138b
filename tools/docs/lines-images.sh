#!/bin/sh
# Pictures of docs/lines.md (run from the worktree root with the built CLI).
set -e
B=build/apps/cli/primshade
O=docs/images/lines
M=/usr/share/assimp/models
mkdir -p $O
$B render tests/data/lines/cube.obj --flat -s tests/data/lines/cube_lines.json --size 480x360 -o $O/cube.png -q
$B render $M/Collada/duck.dae -s builtin:ink --size 640x480 -o $O/duck_ink.png -q
$B render -s builtin:comic --size 640x360 -o $O/scene_comic.png -q
$B render $M/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb -s builtin:ink --size 640x480 -o $O/engine_ink.png -q
$B render $M/PLY/Wuson.ply -s builtin:cel --size 640x480 -o $O/wuson_cel.png -q
$B render $M/Collada/duck.dae -s builtin:comic --size 640x480 -o $O/duck_comic.png -q
git show 2a36904:styles/comic.json > /tmp/comic_before.json  # the preset before lines
$B render $M/Collada/duck.dae -s /tmp/comic_before.json --size 640x480 -o $O/duck_comic_before.png -q
# Intersection lines (red): three boxes, and the parts of 2CylinderEngine where they cross.
$B render tests/data/lines/boxes.obj -s tests/data/lines/ink_intersections.json --size 480x360 -o $O/boxes_intersections.png -q
$B render $M/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb -s tests/data/lines/ink_intersections.json --size 960x640 --camera 60,25,1.6 -o $O/engine_intersections.png -q
# Suggestive contours (blue) on the duck.
$B render $M/Collada/duck.dae -s tests/data/lines/ink_contours.json --size 640x480 -o $O/duck_contours.png -q
# shade of render's G-buffer: image-space lines.
$B render $M/Collada/duck.dae -s builtin:ink --size 480x360 -o $O/duck_ink_render.png --gbuffer-out /tmp/duck_g.exr -q
$B shade /tmp/duck_g.exr -s builtin:ink -o $O/duck_ink_shade.png -q
# shade on Blender's passes (after `ctest -R blender.parity_renders`).
$B shade build/tests/blender/parity/blender/0001_passes.exr -s builtin:ink -o $O/blender_passes_ink.png -q
