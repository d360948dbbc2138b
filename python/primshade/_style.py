"""Styles as Python objects over the style file format (docs/STYLE_FORMAT.md).

A Style holds the canonical JSON of the C++ writer (every key, defaults included) as plain
dicts and lists. Every edit goes through the C++ parser: the edited document is serialised
to JSON and parsed by core's parseStyle, so a bad value raises StyleError with exactly the
message a style file would give ("layers[0].cutoff: 200 is outside [0.01, 180]") and the
style keeps its previous value. Objects reached through a style (``style.layers[0]``,
``layer.light``, ``layer.ramp.stops[1]``) are live views of it, addressed by position.

Objects made on their own (``Layer(...)``, ``Light(...)``, ``Ramp(...)``, ``Stop(...)``,
``Curve(...)``, ``RampCurve(...)``) are small documents of their own, checked by the same
parser inside a minimal style (their error paths are relative: "cutoff: 200 is outside
[0.01, 180]"); putting one into a style copies it. A detached Curve is checked for its form
(driver, keys, interpolation); the range of its y values is checked where it is assigned,
since that depends on the parameter.
"""

from __future__ import annotations

import copy
import json
import math
import os
from typing import Any, Iterable, Iterator

from . import _primshade

StyleError = _primshade.StyleError

# The keys of a layer that are params (a number or a curve), SPEC §2 plus opacity: core's
# description of a layer (include/primshade/core/layer_schema.hpp), through the binding.
_PARAM_KEYS = tuple(_primshade.layer_param_keys)
_DIRECTION_LIGHT = {"direction": [0, 0, 1]}


def _json_path(path: tuple) -> str:
    text = ""
    for key in path:
        if isinstance(key, int):
            text += f"[{key}]"
        else:
            text += ("." if text else "") + key
    return text


def _style_error(file: str, errors: list[str]) -> StyleError:
    exc = StyleError(f"{file}: " + "; ".join(errors))
    exc.errors = list(errors)
    exc.file = file
    return exc


def _plain(value: Any, path: tuple, file: str) -> Any:
    """JSON-ready copy of a value given in Python (views, tuples, numpy numbers)."""
    if isinstance(value, _Node):
        return value.to_dict()
    if isinstance(value, dict):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise _style_error(file, [f"{_json_path(path) or '$'}: key {k!r} is not a string"])
            out[k] = _plain(v, path + (k,), file)
        return out
    if isinstance(value, (list, tuple)):
        return [_plain(v, path + (i,), file) for i, v in enumerate(value)]
    if hasattr(value, "tolist") and not isinstance(value, (str, bytes)):  # numpy arrays and scalars
        return _plain(value.tolist(), path, file)
    if isinstance(value, bool) or value is None or isinstance(value, str):
        return value
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        if not math.isfinite(value):
            raise _style_error(file, [f"{_json_path(path) or '$'}: {value} is not a finite number "
                                      "(style files hold finite numbers only)"])
        return value
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    raise _style_error(file, [f"{_json_path(path) or '$'}: a {type(value).__name__} has no place in a style"])


def _leaf(value: Any) -> Any:
    """Lists read as tuples (colours, directions, keys): assign a new value to change one."""
    if isinstance(value, list):
        return tuple(_leaf(v) for v in value)
    return value


class _Document:
    """The dict tree behind one Style or one detached object, and how to check it."""

    def __init__(self, data: dict, file: str, host: tuple | None = None, kind: str = "style") -> None:
        # host: None for a style; else (template style dict, path of this object in it).
        self.file = file
        self.host = host
        self.kind = kind
        self.text = ""  # canonical JSON of the style (styles only), for shade and render
        self.data = self._check(data)

    def _check(self, data: Any) -> Any:
        if self.host is None:
            self.text = _primshade.canonical_style(json.dumps(data, allow_nan=False), self.file)
            return json.loads(self.text)
        template, path = self.host
        style = copy.deepcopy(template)
        target = style
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = data
        fix = None
        if self.kind == "curve" and isinstance(data, dict) and data.get("driver") == "light_facing":
            # A light's own azimuth may not be driven by light_facing; the form is checked
            # with a time driver and the driver given back.
            target[path[-1]] = dict(data, driver="time")
            fix = "light_facing"
        try:
            canonical = json.loads(_primshade.canonical_style(json.dumps(style, allow_nan=False), self.file))
        except StyleError as e:
            raise _style_error(self.file, [self._relative(m) for m in e.errors]) from None
        for key in path:
            canonical = canonical[key]
        if fix:
            canonical["driver"] = fix
        return canonical

    def _relative(self, message: str) -> str:
        p = _json_path(self.host[1])
        if message.startswith(p + "."):
            return message[len(p) + 1:]
        if message.startswith(p + "[") or message.startswith(p + ":"):
            rest = message[len(p):]
            return ("$" + rest) if rest.startswith(":") else rest
        return message

    def at(self, path: tuple) -> Any:
        value = self.data
        for key in path:
            value = value[key]
        return value

    def update(self, path: tuple, changes: dict) -> None:
        """Sets (or, for None on an optional key, removes) keys of the object at `path`."""
        new = copy.deepcopy(self.data)
        target = new
        for key in path:
            target = target[key]
        for name, value in changes.items():
            if value is None and isinstance(target, dict):
                target.pop(name, None)
            else:
                target[name] = _plain(value, path + (name,), self.file)
        self.data = self._check(new)

    def replace(self, path: tuple, value: Any) -> None:
        new = copy.deepcopy(self.data)
        if not path:
            new = _plain(value, (), self.file)
        else:
            target = new
            for key in path[:-1]:
                target = target[key]
            target[path[-1]] = _plain(value, path, self.file)
        self.data = self._check(new)


class _Node:
    """A live view of one JSON object in a document."""

    __slots__ = ("_doc", "_path")
    _children: dict = {}
    _optional: tuple = ()

    def __init__(self) -> None:  # detached objects: see the subclasses
        raise TypeError(f"{type(self).__name__} cannot be made on its own")

    @classmethod
    def _view(cls, doc: _Document, path: tuple = ()) -> Any:
        obj = object.__new__(cls)
        object.__setattr__(obj, "_doc", doc)
        object.__setattr__(obj, "_path", path)
        return obj

    def _adopt(self, other: "_Node") -> None:
        object.__setattr__(self, "_doc", other._doc)
        object.__setattr__(self, "_path", other._path)

    def _data(self) -> dict:
        return self._doc.at(self._path)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        data = self._data()
        if name not in data:
            if name in self._optional:
                return None
            raise AttributeError(f"{type(self).__name__} has no key {name!r} (keys: {', '.join(data)})")
        return self._wrap(name, data[name])

    def _wrap(self, name: str, value: Any) -> Any:
        child = self._children.get(name)
        if child is None:
            return _leaf(value)
        if isinstance(child, type):
            return child._view(self._doc, self._path + (name,))
        return child(self._doc, self._path + (name,), value)

    def __setattr__(self, name: str, value: Any) -> None:
        if name.startswith("_"):
            raise AttributeError(f"cannot set {name}")
        self._doc.update(self._path, {name: value})

    def __delattr__(self, name: str) -> None:
        self._doc.update(self._path, {name: None})

    def update(self, **changes: Any) -> None:
        """Sets several keys at once, checked together (None removes an optional key):
        ``light.update(direction=None, azimuth=30, elevation=20)``."""
        self._doc.update(self._path, changes)

    def to_dict(self) -> dict:
        """A deep copy of this object as the style file writes it (every key)."""
        return copy.deepcopy(self._data())

    def __dir__(self) -> Iterable[str]:
        return sorted(set(super().__dir__()) | set(self._data()) | set(self._optional))

    def __eq__(self, other: object) -> bool:
        if isinstance(other, _Node):
            return type(self) is type(other) and self._data() == other._data()
        if isinstance(other, dict):
            return self._data() == other
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return f"{type(self).__name__}({json.dumps(self._data())})"


class _List:
    """A live view of one JSON array of objects (layers, ramp stops)."""

    __slots__ = ("_doc", "_path")
    _item: type = _Node

    def __init__(self, _doc: _Document, _path: tuple) -> None:
        self._doc = _doc
        self._path = _path

    @classmethod
    def _view(cls, doc: _Document, path: tuple) -> Any:
        return cls(doc, path)

    def _data(self) -> list:
        return self._doc.at(self._path)

    def __len__(self) -> int:
        return len(self._data())

    def _index(self, i: int) -> int:
        n = len(self)
        j = i + n if i < 0 else i
        if not 0 <= j < n:
            raise IndexError(f"{_json_path(self._path)}[{i}]: index out of range ({n} items)")
        return j

    def __getitem__(self, i: int | slice) -> Any:
        if isinstance(i, slice):
            return [self[j] for j in range(*i.indices(len(self)))]
        return self._item._view(self._doc, self._path + (self._index(i),))

    def __iter__(self) -> Iterator[Any]:
        return (self[j] for j in range(len(self)))

    def _edit(self, fn) -> None:
        items = copy.deepcopy(self._data())
        fn(items)
        self._doc.replace(self._path, items)

    def __setitem__(self, i: int, value: Any) -> None:
        j = self._index(i)
        self._edit(lambda items: items.__setitem__(j, value))

    def __delitem__(self, i: int) -> None:
        j = self._index(i)
        self._edit(lambda items: items.__delitem__(j))

    def append(self, value: Any) -> Any:
        """Appends a copy of `value` (a view, a detached object or a dict); returns its view."""
        self._edit(lambda items: items.append(value))
        return self[-1]

    def insert(self, i: int, value: Any) -> Any:
        n = len(self)
        j = max(0, min(n, i + n if i < 0 else i))
        self._edit(lambda items: items.insert(j, value))
        return self[j]

    def extend(self, values: Iterable[Any]) -> None:
        values = list(values)
        self._edit(lambda items: items.extend(values))

    def pop(self, i: int = -1) -> dict:
        """Removes item i and returns it as a dict."""
        j = self._index(i)
        removed = copy.deepcopy(self._data()[j])
        self._edit(lambda items: items.pop(j))
        return removed

    def move(self, i: int, j: int) -> None:
        """Moves item i to position j (layer order is paint order: 0 = bottom)."""
        a, b = self._index(i), self._index(j)
        self._edit(lambda items: items.insert(b, items.pop(a)))

    def to_list(self) -> list:
        return copy.deepcopy(self._data())

    def __eq__(self, other: object) -> bool:
        if isinstance(other, _List):
            return self._data() == other._data()
        if isinstance(other, list):
            return self._data() == other
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        return "[" + ", ".join(repr(x) for x in self) + "]"


# ---- the kinds of objects ------------------------------------------------------------------


def _detached(cls, kind: str, host: dict, path: tuple, fields: dict) -> Any:
    data = {k: v for k, v in fields.items() if v is not None}
    doc = _Document(_plain(data, (), f"<{kind}>"), f"<{kind}>", (host, path), kind)
    return cls._view(doc, ())


def _minimal_style(layer: dict | None = None) -> dict:
    return {"primshade_style": 1, "layers": [layer if layer is not None else {"light": _DIRECTION_LIGHT}]}


class Curve(_Node):
    """A parameter keyed on a driver (SPEC §6): ``Curve("time", [(0, 30), (2, 90)])``.

    driver: "time" (seconds), "depth", "facing", "light_facing" or "distance"; keys: (x, y)
    pairs, x strictly increasing, y in the parameter's file unit (degrees for angles);
    interpolation: "linear", "smooth" or "constant". Constant beyond the first and last key.
    """

    __slots__ = ()

    def __init__(self, driver: Any = "time", keys: Any = (), interpolation: str = "linear") -> None:
        layer = {"light": {"azimuth": 0, "elevation": 0}}
        other = _detached(Curve, "curve", _minimal_style(layer), ("layers", 0, "light", "azimuth"),
                          {"driver": driver, "keys": keys, "interpolation": interpolation})
        self._adopt(other)


def _param(doc: _Document, path: tuple, value: Any) -> Any:
    return Curve._view(doc, path) if isinstance(value, dict) else value


class Stop(_Node):
    """One ramp stop: ``Stop(0.5, "#ff8800", alpha=1)``; pos in [0, 1], colour "#rrggbb" or
    (r, g, b) sRGB-encoded in [0, 1], alpha in [0, 1]."""

    __slots__ = ()

    def __init__(self, pos: Any = 0.0, color: Any = "#ffffff", alpha: float | None = None) -> None:
        layer = {"light": _DIRECTION_LIGHT, "ramp": {"stops": [None]}}
        other = _detached(Stop, "stop", _minimal_style(layer), ("layers", 0, "ramp", "stops", 0),
                          {"pos": pos, "color": color, "alpha": alpha})
        self._adopt(other)


class StopList(_List):
    __slots__ = ()
    _item = Stop


class Ramp(_Node):
    """The colour profile K(p) of a layer: ``Ramp([Stop(0, "#000000"), Stop(1, "#ffffff")],
    interpolation="constant", domain="cutoff", offset=0, slope=1)``. Stops may also be
    (pos, colour) or (pos, colour, alpha) tuples or dicts."""

    __slots__ = ()
    _children = {"stops": StopList}

    def __init__(self, stops: Any = None, interpolation: str | None = None, domain: str | None = None,
                 offset: float | None = None, slope: float | None = None) -> None:
        layer = {"light": _DIRECTION_LIGHT, "ramp": None}
        other = _detached(Ramp, "ramp", _minimal_style(layer), ("layers", 0, "ramp"),
                          {"stops": _stops(stops if stops is not None else [Stop()]),
                           "interpolation": interpolation, "domain": domain, "offset": offset, "slope": slope})
        self._adopt(other)


def _stops(stops: Any) -> list:
    out = []
    for s in stops:
        if isinstance(s, (tuple, list)):
            s = {"pos": s[0], "color": s[1], **({"alpha": s[2]} if len(s) > 2 else {})}
        out.append(s)
    return out


class RampCurve(_Node):
    """A ramp keyed on a driver (SPEC §6): ``RampCurve("time", [(0, ramp_a), (1, ramp_b)])``.
    Every key ramp has the same stop count; pos, colour and alpha interpolate stop by stop;
    interpolation, domain, offset and slope come from the first key."""

    __slots__ = ()

    def __init__(self, driver: Any = "time", keys: Any = (), interpolation: str | None = None) -> None:
        layer = {"light": _DIRECTION_LIGHT, "ramp": None}
        other = _detached(RampCurve, "ramp", _minimal_style(layer), ("layers", 0, "ramp"),
                          {"driver": driver, "keys": [[x, r] for x, r in keys], "interpolation": interpolation})
        self._adopt(other)

    @property
    def keys(self) -> list:
        """(x, Ramp) pairs; the ramps are live views."""
        return [(k[0], Ramp._view(self._doc, self._path + ("keys", i, 1))) for i, k in enumerate(self._data()["keys"])]

    @keys.setter
    def keys(self, value: Any) -> None:
        self._doc.update(self._path, {"keys": [[x, r] for x, r in value]})

    def __setattr__(self, name: str, value: Any) -> None:
        if name == "keys":
            RampCurve.keys.fset(self, value)  # type: ignore[attr-defined]
        else:
            super().__setattr__(name, value)


def _ramp(doc: _Document, path: tuple, value: Any) -> Any:
    return Ramp._view(doc, path) if "stops" in value else RampCurve._view(doc, path)


class Anchor(_Node):
    """``{"point": [x, y, z]}``: the object-space point a light's primitive snaps to."""

    __slots__ = ()


class Shadows(_Node):
    """``{"softness": degrees, "strength": s}``: the light casts shadows (SPEC §3b)."""

    __slots__ = ()


class Light(_Node):
    """A layer's light (SPEC §3): ``Light(direction=(0.4, 0.6, 0.7), space="view")`` or
    ``Light(azimuth=30, elevation=45)`` (degrees; params, so curves too); space "view",
    "world" (default) or "object"; colour multiplies the ramp colour; anchor
    ``{"point": (x, y, z)}`` snaps the primitive's centre to an object-space point; shadows
    ``{"softness": 0, "strength": 1}`` makes it cast shadows (SPEC §3b)."""

    __slots__ = ()
    _children = {"azimuth": _param, "elevation": _param, "anchor": Anchor, "shadows": Shadows}
    _optional = ("direction", "azimuth", "elevation", "anchor", "shadows")

    def __init__(self, direction: Any = None, azimuth: Any = None, elevation: Any = None, space: str | None = None,
                 color: Any = None, anchor: Any = None, shadows: Any = None) -> None:
        if direction is None and azimuth is None and elevation is None:
            direction = (0, 0, 1)
        layer = {"light": None}
        other = _detached(Light, "light", _minimal_style(layer), ("layers", 0, "light"),
                          {"direction": direction, "azimuth": azimuth, "elevation": elevation, "space": space,
                           "color": color, "anchor": anchor, "shadows": shadows})
        self._adopt(other)


class Layer(_Node):
    """One shading primitive and how it composites (SPEC §2, §4).

    ``Layer(light=Light(direction=(0, 0, 1), space="view"), cutoff=75, falloff=75,
    ramp=Ramp([Stop(0, "#ffd166")]))``. Keys and domains: name, enabled, blend ("over",
    "add", "multiply", "screen", "lighten", "darken"), opacity [0, 1], light, specularity α
    [0, 1], extent τ [-180, 180]°, cutoff c [0.01, 180]°, falloff f [0, 180]°, anisotropy λ
    [-0.999, 0.999], enhancement μ [-180, 180]°, transition χ [-1000, 1000], ramp. Numeric
    keys take a number or a Curve. Without a light, the light is (0, 0, 1) in world space.
    """

    __slots__ = ()
    _children = {"light": Light, "ramp": _ramp, **{k: _param for k in _PARAM_KEYS}}

    def __init__(self, light: Any = None, **keys: Any) -> None:
        fields = {"light": light if light is not None else {"direction": [0, 0, 1]}, **keys}
        other = _detached(Layer, "layer", _minimal_style(), ("layers", 0), fields)
        self._adopt(other)


class LayerList(_List):
    __slots__ = ()
    _item = Layer

    def by_name(self, name: str) -> Layer:
        """The first layer called `name`."""
        for layer in self:
            if layer.name == name:
                return layer
        raise KeyError(name)


class Curvature(_Node):
    """``{"source": "object" | "screen", "scale": 1}`` (SPEC §5)."""

    __slots__ = ()


class Style(_Node):
    """A style: a stack of shading primitives composited like painting layers.

    Make one with ``Style.load(path)`` (a style file or ``"builtin:<preset>"``),
    ``Style.from_dict(d)``, ``Style.from_json(text)`` or ``Style(layers=[...], base=...)``.
    Keys (docs/STYLE_FORMAT.md): name, base (colour), background (colour or "transparent"),
    blend_space ("srgb" | "linear"), curvature, depth_range ((near, far) or None), layers.
    Every assignment is checked by the C++ style parser and raises StyleError naming the
    JSON path, leaving the style unchanged. ``to_dict()`` gives what ``save`` writes;
    ``Style.from_dict(s.to_dict()) == s``.
    """

    __slots__ = ()
    _children = {"layers": LayerList, "curvature": Curvature}
    _optional = ("depth_range",)

    def __init__(self, layers: Any = (), **keys: Any) -> None:
        data = {"primshade_style": 1, "layers": list(layers), **keys}
        self._adopt(Style._view(_Document(_plain(data, (), "<style>"), "<style>")))

    @classmethod
    def _of(cls, doc: _Document) -> "Style":
        return cls._view(doc, ())

    @classmethod
    def load(cls, path: str | os.PathLike) -> "Style":
        """Reads a style file (or ``"builtin:<preset>"``); raises StyleError / Error."""
        path = os.fspath(path)
        text = _primshade.load_style(path)
        # A preset is no file the user has: errors of later edits name "<style>", not it.
        return cls._of(_Document(json.loads(text), "<style>" if path.startswith("builtin:") else path))

    @classmethod
    def preset(cls, name: str) -> "Style":
        """A built-in preset (``presets()`` lists them)."""
        return cls.load("builtin:" + name)

    @classmethod
    def from_dict(cls, data: dict, source: str = "<style>") -> "Style":
        """A style from the dict a style file's JSON gives (``primshade_style`` required)."""
        return cls._of(_Document(_plain(data, (), source), source))

    @classmethod
    def from_json(cls, text: str, source: str = "<style>") -> "Style":
        """A style from style-file text (strict JSON, as files)."""
        return cls._of(_Document(json.loads(_primshade.canonical_style(text, source)), source))

    def to_json(self) -> str:
        """The canonical style-file text (what ``save`` writes)."""
        return self._doc.text

    def save(self, path: str | os.PathLike) -> None:
        """Writes the style file atomically (temporary file, then rename)."""
        _primshade.save_style(self._doc.text, os.fspath(path))

    def copy(self) -> "Style":
        """An independent style with the same values (views of this one keep seeing this one)."""
        return Style.from_dict(self.to_dict(), self._doc.file)

    def __copy__(self) -> "Style":
        return self.copy()

    def __deepcopy__(self, memo: dict) -> "Style":
        return self.copy()

    def __reduce__(self):  # pickle as the style file text
        return (Style.from_json, (self.to_json(), self._doc.file))

    def __repr__(self) -> str:
        d = self._data()
        names = ", ".join(repr(layer.get("name", "")) for layer in d["layers"])
        return f"Style(name={d['name']!r}, layers=[{names}])"


def as_style(style: Any) -> Style:
    """A Style from a Style, a dict, a path or ``"builtin:<preset>"``."""
    if isinstance(style, Style):
        return style
    if isinstance(style, dict):
        return Style.from_dict(style)
    if isinstance(style, (str, os.PathLike)):
        return Style.load(style)
    raise TypeError(f"style: expected a Style, a dict or a path, got {type(style).__name__}")


def presets() -> list[str]:
    """The built-in preset names (``Style.preset(name)``, ``"builtin:<name>"``)."""
    return list(_primshade.preset_names())
