"""primshade: dynamic stylized shading primitives from Python (docs/python.md).

Styles (``Style``, ``Layer``, ``Light``, ``Ramp``, ``Stop``, ``Curve``, ``RampCurve``) are
checked by the C++ style parser, so they raise the errors a style file would.
``shade(gbuffer, style)`` runs the C++ engine on numpy G-buffers; ``render(scene, style)``
rasterises meshes with the headless renderer; both return ``Image``, an H x W x 4 float32
numpy array that shows itself in notebooks.
"""

from __future__ import annotations

# The standard library and numpy under private names: `dir(primshade)` lists primshade's
# own names only (test_namespace_holds_only_primshades_names).
import math as _math
import os as _os
import threading as _threading
import typing as _typing


def _explain_failed_import(error: ImportError) -> ImportError:
    """An ImportError that says which interpreter the compiled module needs, when the one
    running is another (the extension is built for one CPython: docs/python.md)."""
    import glob
    import sys
    here = _os.path.dirname(_os.path.abspath(__file__))
    built = sorted(_os.path.basename(f) for f in glob.glob(_os.path.join(here, "_primshade*.so")))
    running = f"{sys.version_info.major}.{sys.version_info.minor}"
    if not built:
        return ImportError(f"primshade: the compiled module _primshade is missing from {here}: build the "
                           "project (scripts/build.sh) and use PYTHONPATH=build/python, or install it "
                           f"(cmake --install build --prefix ~/.local) ({error})")
    tags = [t for f in built for t in f.split(".") if t.startswith("cpython-")]
    wanted = sorted({f"{t.split('-')[1][0]}.{t.split('-')[1][1:]}" for t in tags if len(t.split("-")) > 1})
    if wanted and running not in wanted:
        return ImportError(f"primshade was built for Python {' or '.join(wanted)} ({built[0]}), but this is Python "
                           f"{running} ({sys.executable}): run it with python{wanted[0]} (Debian's /usr/bin/python3), "
                           "or rebuild primshade with this interpreter's development files")
    if getattr(error, "name", None) == "numpy":
        return ImportError(f"primshade needs numpy, which this Python ({sys.executable}) does not have: "
                           "apt-get install python3-numpy, or run Debian's /usr/bin/python3")
    return ImportError(f"primshade: the compiled module {built[0]} did not load: {error}")


# The interpreter is checked before numpy: under another Python, numpy is often the first
# import to fail, and the useful message is which Python primshade was built for.
try:
    import numpy as _np

    from . import _primshade
except ImportError as _error:
    raise _explain_failed_import(_error) from _error
from ._images import Image, Result, linear_to_srgb, srgb_to_linear
from ._style import (Anchor, Curvature, Curve, Layer, LayerList, Light, Ramp, RampCurve, Shadows, Stop, StopList,
                     Style, StyleError, as_style, presets)

if _typing.TYPE_CHECKING:
    from typing import Any, Iterable, Sequence

__version__: str = _primshade.__version__
Error = _primshade.Error
SettingError = _primshade.SettingError
GBuffer = _primshade.GBuffer
Mesh = _primshade.Mesh
Scene = _primshade.Scene
Renderer = _primshade.Renderer

__all__ = [
    "Error", "StyleError", "SettingError", "Style", "Layer", "Light", "Ramp", "Stop", "Curve", "RampCurve",
    "Curvature", "Anchor", "Shadows", "LayerList", "StopList", "GBuffer", "Mesh", "Scene", "Renderer", "Image", "Result",
    "shade", "render", "contact_sheet", "read_gbuffer", "analytic_gbuffer", "load_mesh", "load_scene",
    "default_scene", "presets", "srgb_to_linear", "linear_to_srgb", "as_style", "as_gbuffer", "as_mesh",
]

_GBUFFER_KEYS = ("normal", "position", "tangent", "curvature", "coverage", "world_to_camera", "object_to_world",
                 "projection", "depth_range", "albedo", "material", "materials")


def read_gbuffer(path: str | _os.PathLike) -> GBuffer:
    """Reads a G-buffer: a multi-channel OpenEXR file (N.X N.Y N.Z, optional P.*, T.*, K, A)
    or a folder of PFM files (normal.pfm, position.pfm, tangent.pfm, curvature.pfm,
    coverage.pfm), with the checks of ``primshade shade``. ``"builtin:shapes"`` is not a
    path: use ``analytic_gbuffer(w, h)``."""
    return _primshade.read_gbuffer(_os.fspath(path))


def analytic_gbuffer(width: int, height: int) -> GBuffer:
    """The built-in G-buffer ``builtin:shapes``: a ray-cast sphere and torus in perspective."""
    return _primshade.analytic_gbuffer(width, height)


def as_gbuffer(gbuffer: Any) -> GBuffer:
    """A GBuffer from a GBuffer, a dict of arrays (keys as GBuffer's constructor) or a path."""
    if isinstance(gbuffer, GBuffer):
        return gbuffer
    if isinstance(gbuffer, dict):
        unknown = set(gbuffer) - set(_GBUFFER_KEYS)
        if unknown:
            raise ValueError(f"gbuffer: unknown key(s) {', '.join(sorted(unknown))} (known: {', '.join(_GBUFFER_KEYS)})")
        if "normal" not in gbuffer:
            raise ValueError("gbuffer: the normal array is required")
        return GBuffer(**gbuffer)
    if isinstance(gbuffer, (str, _os.PathLike)):
        return read_gbuffer(gbuffer)
    raise TypeError(f"gbuffer: expected a GBuffer, a dict of arrays or a path, got {type(gbuffer).__name__}")


def _result(raw: dict, style: Style, encoding: str, want_result: bool, **extra: Any) -> Image | Result:
    image = Image(raw["image"], encoding, raw["transparent"], style.blend_space)
    image.timings = dict(raw["timings"])
    if not want_result:
        return image
    return Result(image, list(raw["u"]), list(raw["intensity"]), list(raw["layers"]), **extra)


def _with_materials(style: Style, materials: dict | None) -> Style:
    """``style`` with per-material styles (SPEC §4c) added after its own "materials" (a glob
    given again replaces the style's entry). A value is a Style or a dict (its background,
    blend_space and materials are the top level's and dropped), "builtin:<preset>", or a
    style file path (relative to the current folder)."""
    if not materials:
        return style
    if not isinstance(materials, dict):
        raise TypeError(f"materials: expected a dict {{glob: style}}, got {type(materials).__name__}")
    data = style.to_dict()
    merged = dict(data.get("materials", {}))
    for glob, value in materials.items():
        if isinstance(value, str) and value.startswith("builtin:"):
            value = Style.load(value)
        if isinstance(value, Style):
            value = value.to_dict()
        if isinstance(value, dict):
            value = {k: v for k, v in value.items() if k not in ("background", "blend_space", "materials")}
        elif isinstance(value, (str, _os.PathLike)):
            value = _os.path.abspath(_os.fspath(value))
        else:
            raise TypeError(f"materials[{glob!r}]: expected a Style, a dict or a style file path, "
                            f"got {type(value).__name__}")
        merged.pop(glob, None)
        merged[glob] = value
    data["materials"] = merged
    return Style.from_dict(data, style._doc.file)


def shade(gbuffer: Any, style: Any, time: float = 0.0, aovs: bool = False, threads: int = 0, smooth: bool = True,
          encoding: str = "linear", reference: bool = False, materials: dict | None = None) -> Image | Result:
    """Shades a G-buffer with a style on the CPU (the engine of ``primshade shade``).

    gbuffer: a GBuffer, a dict of numpy arrays (normal, position, tangent: H x W x 3;
    curvature, coverage: H x W; view space, row 0 at the top; see GBuffer) or a path to an
    .exr file or a PFM folder. style: a Style, a dict, a style file or "builtin:<preset>".
    time: seconds, for time curves. threads: 0 uses every core, 1 the calling thread only
    (as --threads). smooth: the edge smoothing of hard steps and constant ramps (on by
    default, as in render; AOVs are always exact). reference: the scalar C++ reference
    instead of the SIMD engine. materials: per-material styles ``{glob: style}`` added to
    the style's own "materials" (SPEC §4c; a Style, a dict, "builtin:<preset>" or a file),
    matched against the G-buffer's ``materials`` names through its ``material`` indices;
    the G-buffer's ``albedo`` feeds ``"base": "material"`` and tints.

    Returns an Image (H x W x 4 float32) in ``encoding``: "linear" (default: linear light,
    premultiplied when the background is transparent: what the CLI writes to EXR),
    "display" (sRGB-encoded, straight alpha: the PNG values) or "blend" (the blend space).
    With aovs=True, a Result with the image, per enabled layer u (radians) and I, and
    ``timings`` (ms, measured in C++: frame setup, cpu::shade itself, the encoding).

    A dict or path is converted to a GBuffer on each call (the H x W x 3 arrays are split
    into the engine's planes); build a GBuffer once to shade it many times without copies.
    The GIL is released while shading.
    """
    gb = as_gbuffer(gbuffer)
    st = _with_materials(as_style(style), materials)
    raw = _primshade.shade(gb, st.to_json(), float(time), bool(aovs), int(threads), bool(smooth), bool(reference),
                           encoding, st._doc.file)
    return _result(raw, st, encoding, aovs, timings=raw["timings"])


_default_scene: Mesh | None = None
_local = _threading.local()


def default_scene() -> Mesh:
    """The built-in scene of ``primshade render`` (a trefoil knot, a sphere and a torus)."""
    global _default_scene
    if _default_scene is None:
        _default_scene = _primshade.default_scene()
    return _default_scene


def load_scene(*paths: str | _os.PathLike, up: str = "auto") -> Scene:
    """Imports mesh files (OBJ, PLY, STL, OFF, glTF/GLB, FBX, Collada, 3DS, Blender) as one
    Scene, as ``primshade render MESH... --up UP`` reads them: each file's own up axis
    (``up="auto"``; ``"y"`` or ``"z"`` reads every file so), one object space, curvature over
    the whole scene, and the files' animation, which ``render(scene, time=t)`` poses."""
    return _primshade.load_scene([_os.fspath(p) for p in paths], up)


def load_mesh(*paths: str | _os.PathLike, up: str = "auto") -> Mesh:
    """The rest pose (time 0) of ``load_scene(*paths, up=up)`` as one prepared Mesh (normals,
    tangents, curvature over the whole scene), in the first file's object space."""
    return load_scene(*paths, up=up).mesh_at(0.0)


def as_mesh(scene: Any) -> Mesh:
    """A Mesh from None (the default scene), a Mesh, a Scene (its rest pose), a path, a list
    of paths (``load_mesh``) or a (positions N x 3, triangles M x 3) pair / dict with
    optional normals."""
    source = _as_scene(scene, "auto")
    return source.mesh_at(0.0) if isinstance(source, Scene) else source


def _as_scene(scene: Any, up: str) -> Mesh | Scene:
    if scene is None:
        return default_scene()
    if isinstance(scene, (Mesh, Scene)):
        return scene
    if isinstance(scene, (str, _os.PathLike)):
        return load_scene(scene, up=up)
    if isinstance(scene, dict):
        return Mesh(scene["positions"], scene["triangles"], scene.get("normals"))
    if isinstance(scene, (list, tuple)):
        if scene and all(isinstance(p, (str, _os.PathLike)) for p in scene):
            return load_scene(*scene, up=up)
        if len(scene) in (2, 3):
            return Mesh(*scene)
    raise TypeError("scene: expected None, a Mesh, a Scene, mesh file path(s) or (positions, triangles) arrays")


def _renderer() -> Renderer:
    r = getattr(_local, "renderer", None)
    if r is None:
        r = _local.renderer = Renderer()
    return r


def render(scene: Any = None, style: Any = "builtin:default", size: Sequence[int] = (640, 360),
           camera: Sequence[float | None] = (30.0, 20.0), fov: float = 30.0, ortho: bool = False, up: str = "auto",
           samples: int = 1, time: float = 0.0, smooth: bool = True, shading: str = "auto", light_turn: float = 0.0,
           aovs: bool = False, gbuffer: bool = False, encoding: str = "linear", coverage_samples: int = 4,
           normal_maps: bool = True, renderer: Renderer | None = None, materials: dict | None = None) -> Image | Result:
    """Renders a scene with a style through the headless renderer (``primshade render``).

    scene: None (the built-in scene), a Mesh, a Scene (``load_scene``), mesh file path(s) or
    (positions, triangles) arrays. size: (width, height). camera: (azimuth, elevation) in
    degrees, or with a third value the distance in bounding-sphere radii (None: fit the
    scene). up: "auto" (default: each file's own up axis, as ``--up auto``; Y for a Mesh),
    "y" or "z"; world +Y is up. fov: vertical degrees, 1 to 170; ortho: orthographic.
    samples: 1, 4, 9 or 16 per pixel; coverage_samples: 1 (hard edges), 4 or 8. time:
    seconds, for time curves and the files' own animation (bones, morphs, node tracks:
    posed as ``render --time``). shading: "gl", "cpu" or "auto" (the faster one here).
    light_turn: degrees that world-space lights turn about world +Y (one frame of
    --light-orbit). normal_maps: False ignores the materials' normal maps (as
    ``--no-normal-maps``). encoding: as in ``shade``. materials: per-material styles, as in
    ``shade``, matched against the scene's material names. Settings outside their domain raise
    SettingError (a ValueError and an Error), with the rules of the CLI.

    Returns an Image; with aovs=True or gbuffer=True a Result, whose ``gbuffer`` (output
    size, with the camera in its header, and the albedo, material indices and names where
    the scene has them) can be edited and given to ``shade``: render ->
    edit -> shade reproduces the render's pixels. One Renderer (a GL context) is kept per
    thread; pass ``renderer=`` to use your own. The GIL is released while rendering.
    """
    source = _as_scene(scene, up)
    st = _with_materials(as_style(style), materials)
    options = _primshade.RenderOptions()
    options.style_source = st._doc.file
    options.width, options.height = (int(v) for v in size)
    options.camera = [float("nan") if v is None else float(v) for v in camera]
    options.fov = float(fov)
    options.ortho = bool(ortho)
    options.up = up
    options.shading = shading
    options.samples = int(samples)
    options.coverage_samples = int(coverage_samples)
    options.smooth = bool(smooth)
    options.normal_maps = bool(normal_maps)
    options.time = float(time)
    options.light_turn = float(light_turn)
    options.aovs = bool(aovs)
    options.keep_gbuffer = bool(gbuffer)
    options.encoding = encoding
    r = renderer if renderer is not None else _renderer()
    raw = r.render(source, st.to_json(), options)
    return _result(raw, st, encoding, aovs or gbuffer, gbuffer=raw["gbuffer"], backend=raw["backend"],
                   timings=raw["timings"])


def contact_sheet(styles: Iterable[Any] | dict, mesh: Any = None, size: Sequence[int] = (256, 256),
                  columns: int | None = None, **render_options: Any) -> Image:
    """One picture of several looks: each style rendered on `mesh` at `size`, tiled left to
    right, top to bottom (``columns`` per row; default about square). Styles: Style objects,
    dicts, paths or "builtin:<preset>" names (or a dict name -> style). The sheet is linear
    light (premultiplied) RGBA; ``sheet.labels`` lists the styles' names in tile order.
    Other keyword arguments go to ``render``."""
    items = list(styles.values()) if isinstance(styles, dict) else list(styles)
    if not items:
        raise ValueError("contact_sheet: give at least one style")
    loaded = [as_style(s) for s in items]
    labels = list(styles.keys()) if isinstance(styles, dict) else [s.name for s in loaded]
    m = _as_scene(mesh, render_options.get("up", "auto"))
    w, h = (int(v) for v in size)
    cols = columns if columns else _math.ceil(_math.sqrt(len(loaded)))
    rows = _math.ceil(len(loaded) / cols)
    sheet = _np.zeros((rows * h, cols * w, 4), dtype=_np.float32)
    transparent = False
    for i, st in enumerate(loaded):
        tile = render(m, st, size=(w, h), **render_options)
        tile = tile.to_linear() if isinstance(tile, Image) else tile.image.to_linear()
        transparent = transparent or tile.transparent
        r, c = divmod(i, cols)
        sheet[r * h:(r + 1) * h, c * w:(c + 1) * w] = tile
    out = Image(sheet, "linear", transparent or len(loaded) < rows * cols)
    out.labels = labels  # type: ignore[attr-defined]
    return out


del annotations  # the __future__ import's name: not primshade's
