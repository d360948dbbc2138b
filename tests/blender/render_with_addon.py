"""Blender side of the parity test, step 3 (tests/blender/run_parity.sh): installs the add-on
from its zip, puts Blender's camera where `primshade render` put its own (read from the
render's G-buffer header), and renders with the add-on's operator: a still with layer AOVs,
then a two-frame animation. Exits 1 on any failure (--python-exit-code 1)."""
import math
import os
import struct
import sys

import bpy
from mathutils import Matrix

zip_path, ref_gbuffer, style, out, fov = sys.argv[sys.argv.index("--") + 1:]

bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
bpy.ops.preferences.addon_enable(module="primshade")
from primshade import exr_header  # noqa: E402  (importable once installed)


def header_matrix(attributes, name):
    kind, raw, _ = attributes[name]
    assert kind == "m44f", (name, kind)
    v = struct.unpack("<16f", raw)
    return Matrix([v[0:4], v[4:8], v[8:12], v[12:16]])


# primshade's camera: object (= Blender world) -> view is objectToWorld * worldToCamera in row
# vectors; Blender's matrix_world (column vectors) is its inverse, transposed. Both cameras
# look down their local -Z with +Y up.
attributes, _, _ = exr_header.read_header(ref_gbuffer)
object_to_view = header_matrix(attributes, "primshade:objectToWorld") @ header_matrix(attributes, "worldToCamera")
scene = bpy.context.scene
camera = scene.camera
camera.matrix_world = object_to_view.inverted().transposed()
camera.data.sensor_fit = "VERTICAL"
camera.data.angle_y = math.radians(float(fov))
camera.data.clip_start = 0.01
camera.data.clip_end = 1000.0

scene.render.resolution_x, scene.render.resolution_y, scene.render.resolution_percentage = 200, 150, 100
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = 16
scene.cycles.use_denoising = False  # Debian's Blender has no OpenImageDenoise
scene.render.filepath = os.path.join(out, "blender", "")
scene.render.image_settings.file_format = "PNG"  # the user's own format, restored by the add-on

bpy.ops.primshade.enable_passes()
settings = scene.primshade
settings.style_source = "FILE"
settings.style_file = style
settings.output_format = "EXR"
settings.smooth = False
settings.write_aovs = True
assert bpy.ops.primshade.render(animation=False) == {"FINISHED"}
assert scene.render.image_settings.file_format == "PNG", "the add-on restores the output format"

# A two-frame animation: one output per frame, the same depth range in both headers.
scene.frame_start, scene.frame_end = 1, 2
sphere = scene.objects["Sphere"]
sphere.keyframe_insert("location", frame=1)
sphere.location.x += 0.5
sphere.keyframe_insert("location", frame=2)
settings.write_aovs = False
settings.output_format = "PNG"
# SPEC §4c: two materials; the add-on numbers them for the render (Pass Index 1, 2 in name
# order: IndexMA is the material index M) and names them in the passes' header.
materials = {"Skin": bpy.data.materials.new("Skin"), "Cloth": bpy.data.materials.new("Cloth")}
for o in scene.objects:
    if o.type == "MESH":
        o.data.materials.clear()
        o.data.materials.append(materials["Skin" if o.name == "Sphere" else "Cloth"])
materials["Cloth"].pass_index = 7
assert bpy.ops.primshade.render(animation=True) == {"FINISHED"}
assert materials["Cloth"].pass_index == 7 and materials["Skin"].pass_index == 0, "pass indices restored"
ranges = []
for frame in (1, 2):
    stem = os.path.join(out, "blender", "%04d" % frame)
    assert os.path.isfile(stem + "_primshade.png"), stem
    header = exr_header.read_header(stem + "_passes.exr")[0]
    kind, raw, _ = header["primshade:depthRange"]
    ranges.append(struct.unpack("<2f", raw))
    kind, raw, _ = header["primshade:materials"]
    names, pos = [], 0
    while pos < len(raw):
        (n,) = struct.unpack_from("<i", raw, pos)
        names.append(raw[pos + 4:pos + 4 + n].decode())
        pos += 4 + n
    assert kind == "stringvector" and names == ["", "Cloth", "Skin"], (kind, names)
assert ranges[0] == ranges[1], ranges
print("render_with_addon: ok, depth range %.4f..%.4f over both frames" % ranges[0])
