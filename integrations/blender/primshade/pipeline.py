"""What "Render with primshade" does, step by step (docs/blender.md): Blender renders the
passes into a multilayer EXR, the add-on adds the camera to its header, `primshade shade`
shades it, and the result lands beside Blender's output.
"""

import os
import shutil
import subprocess
import time

import bpy
from mathutils import Matrix, Vector

from . import exr_header

# Blender's Normal pass is the same in EEVEE, but only Cycles writes Position.
PASS_NAMES = ("Normal", "Position", "Depth")
AOV_NAMES = (("Tangent", "COLOR"), ("Curvature", "VALUE"))


class PrimshadeError(Exception):
    """A step failed; the message is one line for a Blender report."""


def find_primshade(configured):
    """The primshade executable: the add-on preference when set, else primshade on PATH."""
    if configured:
        path = bpy.path.abspath(configured)
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            raise PrimshadeError("primshade executable %r (add-on preferences) is not an executable file" % path)
        return path
    found = shutil.which("primshade")
    if not found:
        raise PrimshadeError("primshade not found on PATH: install it or set its path in the add-on's preferences")
    return found


def enable_passes(scene, view_layer):
    """Turns on what `shade` reads: Cycles, a transparent film (coverage in Combined.A), the
    Normal, Position and Depth passes, the Diffuse Color and Material Index passes (the
    albedo C and material index M of SPEC §4c), and the Tangent and Curvature shader AOVs
    (materials fill them with AOV Output nodes; left empty they read as unknown tangent and
    κ = 0)."""
    scene.render.engine = "CYCLES"
    scene.render.film_transparent = True
    view_layer.use_pass_normal = True
    view_layer.use_pass_position = True
    view_layer.use_pass_z = True
    view_layer.use_pass_diffuse_color = True
    view_layer.use_pass_material_index = True
    for name, kind in AOV_NAMES:
        if name not in view_layer.aovs:
            aov = view_layer.aovs.add()
            aov.name = name
            aov.type = kind


def missing_passes(scene, view_layer):
    """What enable_passes would turn on that `shade` needs (AOVs are optional)."""
    missing = []
    if scene.render.engine != "CYCLES":
        missing.append("Cycles")
    if not scene.render.film_transparent:
        missing.append("transparent film")
    if not view_layer.use_pass_normal:
        missing.append("Normal pass")
    if not view_layer.use_pass_position:
        missing.append("Position pass")
    return missing


def _rigid(matrix):
    """The camera's matrix without scale (a scaled camera object still looks the same)."""
    loc, rot, _ = matrix.decompose()
    return Matrix.Translation(loc) @ rot.to_matrix().to_4x4()


def world_to_camera_rows(camera_object):
    """OpenEXR's worldToCamera of the camera, row by row: row vectors, the camera looking
    down +Z, x right, y up. Blender's camera looks down its local -Z, hence the flip."""
    view = _rigid(camera_object.matrix_world).inverted()  # column vectors, looking down -Z
    flip = Matrix.Diagonal((1.0, 1.0, -1.0, 1.0))
    m = flip @ view
    return [[m[c][r] for c in range(4)] for r in range(4)]  # transpose: row-vector form


def _render_objects(scene, view_layer):
    return [o for o in scene.objects if o.type in {"MESH", "CURVE", "SURFACE", "META", "FONT"}
            and o.visible_get(view_layer=view_layer) and not o.hide_render]


def depth_range(scene, view_layer, frames):
    """SPEC §6's depth range of a render, fixed over `frames`: the view depths of the visible
    objects' bounding sphere's nearest and farthest points, widened to hold every frame."""
    near, far = None, None
    current = scene.frame_current
    try:
        for frame in frames:
            scene.frame_set(frame)
            corners = [o.matrix_world @ Vector(c) for o in _render_objects(scene, view_layer) for c in o.bound_box]
            if not corners or scene.camera is None:
                continue
            centre = sum(corners, Vector()) / len(corners)
            radius = max((c - centre).length for c in corners)
            view = _rigid(scene.camera.matrix_world).inverted()
            depth = -(view @ centre).z
            lo, hi = max(0.0, depth - radius), depth + radius
            near = lo if near is None else min(near, lo)
            far = hi if far is None else max(far, hi)
    finally:
        scene.frame_set(current)
    return (near, far) if near is not None and far - near > 1e-6 else None


def scene_materials(scene, view_layer):
    """The materials of the visible objects, by name: what `numbered_materials` numbers."""
    found = {}
    for o in _render_objects(scene, view_layer):
        for slot in getattr(o, "material_slots", ()):
            if slot.material is not None:
                found[slot.material.name] = slot.material
    return [found[name] for name in sorted(found)]


class numbered_materials:
    """For the render only, material i of scene_materials gets Pass Index i + 1 (index 0:
    no material), so the IndexMA pass is SPEC §4c's material index M and `names` (the
    `primshade:materials` header, "" first) names them; the Pass Indices are restored after."""

    def __init__(self, scene, view_layer):
        self.materials = scene_materials(scene, view_layer)
        self.names = [""] + [m.name for m in self.materials]
        self.saved = []

    def __enter__(self):
        self.saved = [m.pass_index for m in self.materials]
        for i, m in enumerate(self.materials):
            m.pass_index = i + 1
        return self

    def __exit__(self, *exc):
        for m, index in zip(self.materials, self.saved):
            m.pass_index = index
        return False


def frame_stem(scene, frame):
    """Blender's output path of `frame` without its extension (render.filepath, #### filled)."""
    path = scene.render.frame_path(frame=frame)
    return os.path.splitext(path)[0]


def style_time(scene, frame):
    """The style's time in seconds at `frame`: frame / fps, Blender's own clock and that of
    `primshade render --frames` (docs/blender.md)."""
    fps = scene.render.fps / scene.render.fps_base
    return frame / fps


def render_passes(scene, view_layer, frame, exr_path, attributes):
    """Blender renders `frame` into a 32-bit multilayer EXR at exr_path (the scene's own
    output settings are restored afterwards), and the camera goes into its header."""
    settings = scene.render.image_settings
    saved = (scene.render.filepath, settings.file_format, settings.color_depth, settings.exr_codec,
             scene.render.use_file_extension)
    scene.frame_set(frame)
    try:
        settings.file_format = "OPEN_EXR_MULTILAYER"
        settings.color_depth = "32"
        settings.exr_codec = "ZIP"
        scene.render.use_file_extension = False
        scene.render.filepath = exr_path
        if os.path.exists(exr_path):
            os.remove(exr_path)
        try:
            bpy.ops.render.render(write_still=True, layer=view_layer.name, scene=scene.name)
        except RuntimeError as e:
            message = str(e).splitlines()[0].replace("Error: ", "")
            if "OpenImageDenoise" in message:  # Debian's Blender is built without it
                message += " (turn off Render Properties > Sampling > Denoise)"
            raise PrimshadeError("Blender's render failed: " + message) from e
    finally:
        (scene.render.filepath, settings.file_format, settings.color_depth, settings.exr_codec,
         scene.render.use_file_extension) = saved
    if not os.path.isfile(exr_path):
        raise PrimshadeError("Blender wrote no passes file %s" % exr_path)
    camera = scene.camera
    attrs = {"worldToCamera": exr_header.m44f(world_to_camera_rows(camera))}
    attrs["primshade:projection"] = exr_header.string(
        "orthographic" if camera.data.type == "ORTHO" else "perspective")
    attrs.update(attributes)
    exr_header.add_attributes(exr_path, attrs)


def run_shade(executable, exr_path, style, output, time_s, smooth, aov_dir=None, extra=()):
    """`primshade shade` on the passes; raises PrimshadeError with primshade's own message."""
    command = [executable, "shade", exr_path, "-s", style, "-o", output, "--time", repr(time_s), "-q"]
    if not smooth:
        command.append("--no-smooth")
    if aov_dir:
        command += ["--aov-dir", aov_dir]
    command += list(extra)
    try:
        result = subprocess.run(command, capture_output=True, text=True, timeout=600)
    except (OSError, subprocess.TimeoutExpired) as e:
        raise PrimshadeError("cannot run %s: %s" % (executable, e)) from e
    if result.returncode != 0:
        lines = [line for line in result.stderr.splitlines() if line.strip()]
        raise PrimshadeError(lines[-1] if lines else "primshade shade failed (exit %d)" % result.returncode)


def render_with_primshade(scene, view_layer, executable, style, frames, output_format="PNG", smooth=True,
                          write_aovs=False, extra=(), progress=None):
    """Renders and shades `frames`; returns [(frame, output path)] and the timings in seconds.
    The depth range is the same on every frame, so depth-driven looks do not flicker."""
    if scene.camera is None:
        raise PrimshadeError("the scene has no camera")
    if scene.camera.data.type == "PANO":
        raise PrimshadeError("panoramic cameras are not supported (perspective or orthographic)")
    missing = missing_passes(scene, view_layer)
    if missing:
        raise PrimshadeError("needs %s: press 'Enable Needed Passes'" % ", ".join(missing))
    frames = list(frames)
    attributes = {}
    span = depth_range(scene, view_layer, frames)
    if span is not None:
        attributes["primshade:depthRange"] = exr_header.v2f(*span)
    results, timings = [], {"blender": 0.0, "shade": 0.0}
    extension = ".exr" if output_format == "EXR" else ".png"
    for index, frame in enumerate(frames):
        stem = frame_stem(scene, frame)
        os.makedirs(os.path.dirname(stem) or ".", exist_ok=True)
        exr_path = stem + "_passes.exr"
        output = stem + "_primshade" + extension
        t0 = time.monotonic()
        with numbered_materials(scene, view_layer) as numbered:
            if view_layer.use_pass_material_index and len(numbered.names) > 1:
                attributes["primshade:materials"] = exr_header.string_vector(numbered.names)
            render_passes(scene, view_layer, frame, exr_path, attributes)
        t1 = time.monotonic()
        run_shade(executable, exr_path, style, output, style_time(scene, frame), smooth,
                  aov_dir=(stem + "_aov") if write_aovs else None, extra=extra)
        t2 = time.monotonic()
        timings["blender"] += t1 - t0
        timings["shade"] += t2 - t1
        results.append((frame, output))
        if progress:
            progress(index + 1, len(frames))
    return results, timings
