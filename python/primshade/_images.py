"""Images that show themselves in notebooks, and the results of shade and render."""

from __future__ import annotations

import os
import struct
import zlib
from typing import Any

import numpy as np

from . import _primshade

ENCODINGS = ("linear", "display", "blend")


def srgb_to_linear(x: np.ndarray) -> np.ndarray:
    """The sRGB decoding (IEC 61966-2-1), applied above 1 by the same formula."""
    x = np.asarray(x, dtype=np.float32)
    return np.where(x <= 0.04045, x / 12.92, np.power((np.maximum(x, 0.04045) + 0.055) / 1.055, 2.4)).astype(
        np.float32)


def linear_to_srgb(x: np.ndarray) -> np.ndarray:
    """The sRGB encoding (IEC 61966-2-1), applied above 1 by the same formula."""
    x = np.asarray(x, dtype=np.float32)
    return np.where(x <= 0.0031308, x * 12.92,
                    1.055 * np.power(np.maximum(x, 0.0031308), 1.0 / 2.4) - 0.055).astype(np.float32)


def _png_bytes(pixels: np.ndarray) -> bytes:
    """An 8-bit PNG of an H x W x C uint8 array (C = 3 or 4)."""
    h, w, c = pixels.shape
    raw = b"".join(b"\x00" + pixels[y].tobytes() for y in range(h))

    def chunk(kind: bytes, data: bytes) -> bytes:
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    header = struct.pack(">IIBBBBB", w, h, 8, 6 if c == 4 else 2, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b"")


def _quantise(x: np.ndarray) -> np.ndarray:
    """byte = floor(255 clamp(x, 0, 1) + 0.5), NaN -> 0 (as the PNG writer)."""
    x = np.nan_to_num(np.asarray(x, dtype=np.float32), nan=0.0)
    return np.floor(255.0 * np.clip(x, 0.0, 1.0) + 0.5).astype(np.uint8)


class Image(np.ndarray):
    """An H x W x 4 float32 RGBA image (a numpy array) that knows its encoding.

    encoding "linear": linear light, as ``primshade`` writes to EXR: premultiplied by alpha
    when the background is transparent, alpha 1 over an opaque one. "display": sRGB-encoded,
    straight alpha, as written to PNG. "blend": the style's blend space as composited
    (``blend_space``), straight colour, alpha = coverage over a transparent background.
    ``save(path)`` writes .png, .exr or .pfm; notebooks show it through ``_repr_png_``.
    Images returned by shade and render carry ``timings``: milliseconds per stage, measured
    in C++ (shade: frame_ms, shade_ms for cpu::shade itself, encode_ms); others an empty dict.
    """

    encoding: str
    transparent: bool
    blend_space: str
    timings: dict

    def __new__(cls, array: Any, encoding: str = "linear", transparent: bool = False,
                blend_space: str = "srgb") -> "Image":
        if encoding not in ENCODINGS:
            raise ValueError(f"encoding: {encoding!r} is not one of {', '.join(ENCODINGS)}")
        obj = np.asarray(array).view(cls)
        obj.encoding = encoding
        obj.transparent = bool(transparent)
        obj.blend_space = blend_space
        obj.timings = {}
        return obj

    def __array_finalize__(self, obj: Any) -> None:
        self.encoding = getattr(obj, "encoding", "linear")
        self.transparent = getattr(obj, "transparent", False)
        self.blend_space = getattr(obj, "blend_space", "srgb")
        self.timings = {}

    def _rgba(self) -> np.ndarray:
        a = np.asarray(self, dtype=np.float32)
        if a.ndim != 3 or a.shape[2] != 4:
            raise ValueError(f"expected an H x W x 4 image, got shape {a.shape}")
        return a

    def to_linear(self) -> "Image":
        """Linear light, premultiplied when transparent (the EXR encoding)."""
        a = self._rgba()
        if self.encoding == "linear":
            return Image(a.copy(), "linear", self.transparent, self.blend_space)
        rgb = a[..., :3]
        if self.encoding == "display" or self.blend_space == "srgb":
            rgb = srgb_to_linear(rgb)
        if self.transparent:
            rgb = rgb * a[..., 3:4]
        return Image(np.concatenate([rgb, a[..., 3:4]], axis=2).astype(np.float32), "linear", self.transparent,
                     self.blend_space)

    def to_display(self) -> "Image":
        """sRGB-encoded, straight alpha (the PNG encoding)."""
        a = self._rgba()
        if self.encoding == "display":
            return Image(a.copy(), "display", self.transparent, self.blend_space)
        rgb = a[..., :3]
        alpha = a[..., 3:4]
        if self.encoding == "linear":
            if self.transparent:
                rgb = np.where(alpha > 0, rgb / np.where(alpha > 0, alpha, 1), 0)
            rgb = linear_to_srgb(rgb)
        elif self.blend_space == "linear":
            rgb = linear_to_srgb(rgb)
        return Image(np.concatenate([rgb, alpha], axis=2).astype(np.float32), "display", self.transparent,
                     self.blend_space)

    def png_bytes(self) -> bytes:
        """The image as PNG file bytes (RGB over an opaque background, else RGBA)."""
        d = np.asarray(self.to_display())
        return _png_bytes(_quantise(d if self.transparent else d[..., :3]))

    def _repr_png_(self) -> bytes | None:
        if self.ndim != 3 or self.shape[2] != 4:
            return None
        return self.png_bytes()

    def save(self, path: str | os.PathLike) -> None:
        """Writes .png (8-bit sRGB; RGBA when transparent), .jpg (8-bit sRGB JPEG, quality 90;
        a transparent image over black), .exr (float RGBA, linear light) or .pfm (float RGB,
        linear light), atomically, as the command-line tool does."""
        path = os.fspath(path)
        ext = os.path.splitext(path)[1].lower()
        if ext in (".png", ".jpg", ".jpeg"):
            d = np.asarray(self.to_display())
            _primshade.write_image(path, d if self.transparent else d[..., :3])
        else:
            _primshade.write_image(path, np.asarray(self.to_linear()))

    def __reduce__(self):  # pickle keeps the metadata
        base = super().__reduce__()
        return (_rebuild, (np.asarray(self), self.encoding, self.transparent, self.blend_space)) if base else base


def _rebuild(array: np.ndarray, encoding: str, transparent: bool, blend_space: str) -> Image:
    return Image(array, encoding, transparent, blend_space)


class Result:
    """What ``shade(..., aovs=True)`` and ``render(..., aovs=True or gbuffer=True)`` return.

    image: the Image; u and intensity: one H x W float32 array per enabled layer (u in
    radians, pi where not shaded; I(u), 0 where not shaded), exact model values; layers:
    each of those layers' index in ``style.layers``; gbuffer: the render's G-buffer at the
    output size (render with gbuffer=True), else None; backend: "cpu" or "gl" (render);
    timings: milliseconds per render stage.
    """

    def __init__(self, image: Image, u: list, intensity: list, layers: list, gbuffer: Any = None,
                 backend: str | None = None, timings: dict | None = None) -> None:
        self.image = image
        self.u = u
        self.intensity = intensity
        self.layers = layers
        self.gbuffer = gbuffer
        self.backend = backend
        self.timings = timings or {}

    def aov(self, layer: int) -> tuple[np.ndarray, np.ndarray]:
        """(u, I) of style layer `layer` (its index in style.layers); KeyError if disabled."""
        try:
            i = self.layers.index(layer)
        except ValueError:
            raise KeyError(f"layer {layer} is not an enabled layer of this result (enabled: {self.layers})") from None
        return self.u[i], self.intensity[i]

    def _repr_png_(self) -> bytes | None:
        return self.image._repr_png_()

    def __repr__(self) -> str:
        h, w = self.image.shape[:2]
        return f"Result({w}x{h}, {len(self.u)} AOV layers, gbuffer={'yes' if self.gbuffer is not None else 'no'})"
