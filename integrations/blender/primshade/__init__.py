"""primshade for Blender: stylized shading primitives on Blender's render passes.

Render Properties > primshade: pick a preset or a style file, press "Enable Needed Passes"
once, then "Render with primshade" (a still) or "Animation". Blender renders the passes,
`primshade shade` shades them, and the result opens in the image editor and is saved beside
Blender's output (docs/blender.md in the primshade repository).
"""

bl_info = {
    "name": "primshade",
    "author": "primshade",
    "version": (0, 1, 0),
    "blender": (3, 4, 0),
    "location": "Properties > Render > primshade",
    "description": "Dynamic stylized shading primitives (NPAR 2011) on Blender's render passes",
    "category": "Render",
}

import shlex
import subprocess

import bpy
from bpy.props import BoolProperty, EnumProperty, PointerProperty, StringProperty

from . import pipeline

_FALLBACK_PRESETS = (
    "brushed-metal", "cel", "chalk", "comic", "comic-shadows", "default", "facing-rim",
    "hair-sheen", "light-sweep", "plastic", "scientific", "sculpture", "sunset",
    "two-tone", "wrapped", "xtoon-depth",
)
_preset_items = []


def _prefs(context):
    addon = context.preferences.addons.get(__package__)
    return addon.preferences if addon else None


def _presets(self, context):
    """The presets `primshade presets` lists (asked once), else the built-in names."""
    global _preset_items
    if not _preset_items:
        names = list(_FALLBACK_PRESETS)
        try:
            exe = pipeline.find_primshade(_prefs(context).executable if _prefs(context) else "")
            out = subprocess.run([exe, "presets"], capture_output=True, text=True, timeout=10)
            listed = [line.split(":", 1)[1] for line in out.stdout.split() if line.startswith("builtin:")]
            names = listed or names
        except (pipeline.PrimshadeError, OSError, subprocess.SubprocessError):
            pass
        _preset_items = [(n, n.capitalize(), "builtin:" + n) for n in names]
    return _preset_items


class PrimshadePreferences(bpy.types.AddonPreferences):
    bl_idname = __package__

    executable: StringProperty(
        name="primshade executable",
        description="Path of the primshade program; empty: primshade on PATH",
        subtype="FILE_PATH",
        default="",
    )

    def draw(self, context):
        self.layout.prop(self, "executable")


class PrimshadeSettings(bpy.types.PropertyGroup):
    style_source: EnumProperty(
        name="Style",
        items=[("PRESET", "Preset", "A style built into primshade"),
               ("FILE", "File", "A style file (.json, docs/STYLE_FORMAT.md)")],
        default="PRESET",
    )
    preset: EnumProperty(name="Preset", items=_presets)
    style_file: StringProperty(name="Style file", subtype="FILE_PATH", default="")
    output_format: EnumProperty(
        name="Format",
        items=[("PNG", "PNG", "8-bit sRGB"), ("EXR", "OpenEXR", "Float RGBA, linear light")],
        default="PNG",
    )
    smooth: BoolProperty(name="Smooth steps", default=True,
                         description="Smooth hard steps and constant ramps over a pixel")
    write_aovs: BoolProperty(name="Layer AOVs", default=False,
                             description="Also write each layer's u and I as PFM files (<frame>_aov/)")
    extra_args: StringProperty(name="Extra options", default="",
                               description="More options for primshade shade, e.g. --channel curvature=ViewLayer.Pointiness")


def style_argument(settings):
    if settings.style_source == "PRESET":
        return "builtin:" + settings.preset
    if not settings.style_file:
        raise pipeline.PrimshadeError("no style file chosen")
    return bpy.path.abspath(settings.style_file)


class PRIMSHADE_OT_enable_passes(bpy.types.Operator):
    bl_idname = "primshade.enable_passes"
    bl_label = "Enable Needed Passes"
    bl_description = "Cycles, a transparent film, Normal, Position and Depth passes, Tangent and Curvature AOVs"
    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        pipeline.enable_passes(context.scene, context.view_layer)
        self.report({"INFO"}, "primshade: passes enabled")
        return {"FINISHED"}


def _show_image(context, path):
    image = bpy.data.images.load(path, check_existing=True)
    image.reload()
    if bpy.app.background or context.window_manager is None:
        return image
    for window in context.window_manager.windows:
        for area in window.screen.areas:
            if area.type == "IMAGE_EDITOR":
                area.spaces.active.image = image
                return image
    # No image editor open: a new window with one, as Blender's own render window.
    bpy.ops.wm.window_new()
    area = context.window_manager.windows[-1].screen.areas[0]
    area.type = "IMAGE_EDITOR"
    area.spaces.active.image = image
    return image


class PRIMSHADE_OT_render(bpy.types.Operator):
    bl_idname = "primshade.render"
    bl_label = "Render with primshade"
    bl_description = "Blender renders the passes, primshade shades them; the result is saved beside Blender's output"

    animation: BoolProperty(name="Animation", default=False,
                            description="Every frame of the scene's range, the style's time following the frame")

    def execute(self, context):
        scene, settings = context.scene, context.scene.primshade
        prefs = _prefs(context)
        frames = range(scene.frame_start, scene.frame_end + 1, scene.frame_step) if self.animation \
            else [scene.frame_current]
        wm = context.window_manager
        try:
            executable = pipeline.find_primshade(prefs.executable if prefs else "")
            style = style_argument(settings)
            wm.progress_begin(0, len(frames))
            results, timings = pipeline.render_with_primshade(
                scene, context.view_layer, executable, style, frames, settings.output_format, settings.smooth,
                settings.write_aovs, shlex.split(settings.extra_args),
                progress=lambda done, total: wm.progress_update(done))
        except pipeline.PrimshadeError as e:
            self.report({"ERROR"}, "primshade: %s" % e)
            return {"CANCELLED"}
        except (OSError, pipeline.exr_header.ExrError, RuntimeError) as e:
            self.report({"ERROR"}, "primshade: %s" % str(e).splitlines()[0])
            return {"CANCELLED"}
        finally:
            wm.progress_end()
        _show_image(context, results[-1][1])
        self.report({"INFO"}, "primshade: %d frame%s, Blender %.1f s, shade %.1f s -> %s" % (
            len(results), "" if len(results) == 1 else "s", timings["blender"], timings["shade"], results[-1][1]))
        return {"FINISHED"}


class PRIMSHADE_PT_render(bpy.types.Panel):
    bl_label = "primshade"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "render"

    def draw(self, context):
        layout = self.layout
        settings = context.scene.primshade
        layout.use_property_split = True
        layout.prop(settings, "style_source", expand=True)
        if settings.style_source == "PRESET":
            layout.prop(settings, "preset")
        else:
            layout.prop(settings, "style_file")
        layout.prop(settings, "output_format")
        layout.prop(settings, "smooth")
        layout.prop(settings, "write_aovs")
        layout.prop(settings, "extra_args")
        missing = pipeline.missing_passes(context.scene, context.view_layer)
        col = layout.column()
        if missing:
            col.label(text="Needs: " + ", ".join(missing), icon="ERROR")
        col.operator(PRIMSHADE_OT_enable_passes.bl_idname, icon="RENDERLAYERS")
        row = layout.row(align=True)
        row.scale_y = 1.4
        row.operator(PRIMSHADE_OT_render.bl_idname, text="Render with primshade", icon="RENDER_STILL").animation = False
        row.operator(PRIMSHADE_OT_render.bl_idname, text="Animation", icon="RENDER_ANIMATION").animation = True


_classes = (PrimshadePreferences, PrimshadeSettings, PRIMSHADE_OT_enable_passes, PRIMSHADE_OT_render,
            PRIMSHADE_PT_render)


def register():
    for cls in _classes:
        bpy.utils.register_class(cls)
    bpy.types.Scene.primshade = PointerProperty(type=PrimshadeSettings)


def unregister():
    del bpy.types.Scene.primshade
    for cls in reversed(_classes):
        bpy.utils.unregister_class(cls)
