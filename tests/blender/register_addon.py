"""The add-on installs from its zip and registers in `blender -b` (CTest blender.addon_registers):
the panel, the operators and the scene settings exist, "Enable Needed Passes" turns on what
shade reads, and a primshade error comes back as a Blender error report, not a blank image.
Exits 1 on any failure (--python-exit-code 1)."""
import os
import sys
import tempfile

import bpy

zip_path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
bpy.ops.preferences.addon_enable(module="primshade")
assert "primshade" in bpy.context.preferences.addons, "the add-on is enabled"
assert hasattr(bpy.types, "PRIMSHADE_PT_render"), "the panel is registered"
assert bpy.types.PRIMSHADE_PT_render.bl_context == "render", "the panel is in the render properties"
assert hasattr(bpy.ops.primshade, "render") and hasattr(bpy.ops.primshade, "enable_passes")

scene = bpy.context.scene
settings = scene.primshade
# The preset list comes from `primshade presets` (primshade is on PATH in the test).
settings.preset = "comic"
assert settings.preset == "comic"

from primshade import pipeline  # noqa: E402
assert pipeline.missing_passes(scene, bpy.context.view_layer), "factory settings lack the passes"
assert bpy.ops.primshade.enable_passes() == {"FINISHED"}
assert pipeline.missing_passes(scene, bpy.context.view_layer) == []
layer = bpy.context.view_layer
assert layer.use_pass_normal and layer.use_pass_position and scene.render.film_transparent
assert layer.use_pass_diffuse_color and layer.use_pass_material_index  # SPEC §4c: C and M
assert "Tangent" in layer.aovs and "Curvature" in layer.aovs

# An error of primshade's is a Blender error report.
scene.render.resolution_x, scene.render.resolution_y = 32, 24
scene.cycles.samples = 1
scene.cycles.use_denoising = False
scene.render.filepath = os.path.join(tempfile.mkdtemp(), "")
settings.style_source = "FILE"
settings.style_file = "/nonexistent/style.json"
try:
    bpy.ops.primshade.render()
    raise AssertionError("a missing style file must fail")
except RuntimeError as e:
    message = str(e)
    assert "primshade:" in message and "/nonexistent/style.json" in message, message
    print("register_addon: error report:", message.strip())
# And a missing executable, set in the add-on's preferences.
bpy.context.preferences.addons["primshade"].preferences.executable = "/nonexistent/primshade"
try:
    bpy.ops.primshade.render()
    raise AssertionError("a missing executable must fail")
except RuntimeError as e:
    assert "add-on preferences" in str(e), str(e)
print("register_addon: ok")
