# Type stubs of the primshade package (docs/python.md). Docstrings live in the modules.
from os import PathLike
from typing import Any, Iterable, Iterator, Sequence, overload

import numpy as np
import numpy.typing as npt

from ._primshade import Error as Error
from ._primshade import GBuffer as GBuffer
from ._primshade import Mesh as Mesh
from ._primshade import Renderer as Renderer
from ._primshade import Scene as Scene
from ._primshade import SettingError as SettingError
from ._primshade import StyleError as StyleError

__version__: str

_Path = str | PathLike[str]
_Colour = str | Sequence[float]

class _Node:
    def update(self, **changes: Any) -> None: ...
    def to_dict(self) -> dict[str, Any]: ...
    def __getattr__(self, name: str) -> Any: ...
    def __setattr__(self, name: str, value: Any) -> None: ...

class _List:
    def __len__(self) -> int: ...
    def __delitem__(self, i: int) -> None: ...
    def __setitem__(self, i: int, value: Any) -> None: ...
    def insert(self, i: int, value: Any) -> Any: ...
    def extend(self, values: Iterable[Any]) -> None: ...
    def pop(self, i: int = -1) -> dict[str, Any]: ...
    def move(self, i: int, j: int) -> None: ...
    def to_list(self) -> list[Any]: ...

class Curve(_Node):
    driver: str  # "time" | "depth" | "facing" | "light_facing" | "distance"
    keys: tuple[tuple[float, float], ...]
    interpolation: str  # "linear" | "smooth" | "constant"
    def __init__(self, driver: str = "time", keys: Iterable[Sequence[float]] = (),
                 interpolation: str = "linear") -> None: ...

_Param = float | Curve

class Stop(_Node):
    pos: float
    color: _Colour
    alpha: float
    def __init__(self, pos: float = 0.0, color: _Colour = "#ffffff", alpha: float | None = None) -> None: ...

class StopList(_List):
    @overload
    def __getitem__(self, i: int) -> Stop: ...
    @overload
    def __getitem__(self, i: slice) -> list[Stop]: ...
    def __iter__(self) -> Iterator[Stop]: ...
    def append(self, value: Stop | dict[str, Any]) -> Stop: ...

class Ramp(_Node):
    stops: StopList
    interpolation: str  # "linear" | "constant" | "smooth"
    domain: str  # "cutoff" | "full"
    offset: float
    slope: float
    def __init__(self, stops: Iterable[Stop | Sequence[Any] | dict[str, Any]] | None = None,
                 interpolation: str | None = None, domain: str | None = None, offset: float | None = None,
                 slope: float | None = None) -> None: ...

class RampCurve(_Node):
    driver: str
    keys: list[tuple[float, Ramp]]
    interpolation: str
    def __init__(self, driver: str = "time", keys: Iterable[tuple[float, Ramp | dict[str, Any]]] = (),
                 interpolation: str | None = None) -> None: ...

class Anchor(_Node):
    point: tuple[float, float, float]

class Shadows(_Node):
    softness: float  # degrees, [0, 45]
    strength: float  # [0, 1]

class Light(_Node):
    direction: tuple[float, float, float] | None
    azimuth: _Param | None
    elevation: _Param | None
    space: str  # "view" | "world" | "object"
    color: _Colour
    anchor: Anchor | None
    shadows: Shadows | None
    def __init__(self, direction: Sequence[float] | None = None, azimuth: _Param | None = None,
                 elevation: _Param | None = None, space: str | None = None, color: _Colour | None = None,
                 anchor: dict[str, Any] | None = None, shadows: dict[str, float] | None = None) -> None: ...

class Layer(_Node):
    name: str
    enabled: bool
    blend: str  # "over" | "add" | "multiply" | "screen" | "lighten" | "darken"
    opacity: _Param
    light: Light
    specularity: _Param  # α, [0, 1]
    extent: _Param  # τ, degrees, [-180, 180]
    cutoff: _Param  # c, degrees, [0.01, 180]
    falloff: _Param  # f, degrees, [0, 180]
    anisotropy: _Param  # λ, [-0.999, 0.999]
    enhancement: _Param  # μ, degrees, [-180, 180]
    transition: _Param  # χ, [-1000, 1000]
    ramp: Ramp | RampCurve
    def __init__(self, light: Light | dict[str, Any] | None = None, **keys: Any) -> None: ...

class LayerList(_List):
    @overload
    def __getitem__(self, i: int) -> Layer: ...
    @overload
    def __getitem__(self, i: slice) -> list[Layer]: ...
    def __iter__(self) -> Iterator[Layer]: ...
    def append(self, value: Layer | dict[str, Any]) -> Layer: ...
    def by_name(self, name: str) -> Layer: ...

class Curvature(_Node):
    source: str  # "object" | "screen"
    scale: float

class Style(_Node):
    primshade_style: int
    name: str
    base: _Colour
    background: _Colour  # or "transparent"
    blend_space: str  # "srgb" | "linear"
    curvature: Curvature
    depth_range: tuple[float, float] | None
    layers: LayerList
    def __init__(self, layers: Iterable[Layer | dict[str, Any]] = (), **keys: Any) -> None: ...
    @classmethod
    def load(cls, path: _Path) -> Style: ...
    @classmethod
    def preset(cls, name: str) -> Style: ...
    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "<style>") -> Style: ...
    @classmethod
    def from_json(cls, text: str, source: str = "<style>") -> Style: ...
    def to_json(self) -> str: ...
    def save(self, path: _Path) -> None: ...
    def copy(self) -> Style: ...

class Image(np.ndarray[Any, np.dtype[np.float32]]):
    encoding: str  # "linear" | "display" | "blend"
    transparent: bool
    blend_space: str
    timings: dict[str, float]
    labels: list[str]  # contact sheets only
    def __new__(cls, array: npt.ArrayLike, encoding: str = "linear", transparent: bool = False,
                blend_space: str = "srgb") -> Image: ...
    def to_linear(self) -> Image: ...
    def to_display(self) -> Image: ...
    def png_bytes(self) -> bytes: ...
    def _repr_png_(self) -> bytes | None: ...
    def save(self, path: _Path) -> None: ...

class Result:
    image: Image
    u: list[npt.NDArray[np.float32]]
    intensity: list[npt.NDArray[np.float32]]
    layers: list[int]
    gbuffer: GBuffer | None
    backend: str | None
    timings: dict[str, float]
    def aov(self, layer: int) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.float32]]: ...

_StyleLike = Style | dict[str, Any] | _Path
_GBufferLike = GBuffer | dict[str, Any] | _Path
_SceneLike = Mesh | Scene | _Path | Sequence[_Path] | tuple[npt.ArrayLike, npt.ArrayLike] | dict[str, Any] | None

def presets() -> list[str]: ...
def as_style(style: _StyleLike) -> Style: ...
def as_gbuffer(gbuffer: _GBufferLike) -> GBuffer: ...
def as_mesh(scene: _SceneLike) -> Mesh: ...
def read_gbuffer(path: _Path) -> GBuffer: ...
def analytic_gbuffer(width: int, height: int) -> GBuffer: ...
def default_scene() -> Mesh: ...
def load_scene(*paths: _Path, up: str = "auto") -> Scene: ...
def load_mesh(*paths: _Path, up: str = "auto") -> Mesh: ...
def srgb_to_linear(x: npt.ArrayLike) -> npt.NDArray[np.float32]: ...
def linear_to_srgb(x: npt.ArrayLike) -> npt.NDArray[np.float32]: ...
def shade(gbuffer: _GBufferLike, style: _StyleLike, time: float = 0.0, aovs: bool = False, threads: int = 0,
          smooth: bool = True, encoding: str = "linear", reference: bool = False,
          materials: dict[str, _StyleLike] | None = None) -> Image | Result: ...
def render(scene: _SceneLike = None, style: _StyleLike = "builtin:default", size: Sequence[int] = (640, 360),
           camera: Sequence[float | None] = (30.0, 20.0), fov: float = 30.0, ortho: bool = False, up: str = "auto",
           samples: int = 1, time: float = 0.0, smooth: bool = True, shading: str = "auto", light_turn: float = 0.0,
           aovs: bool = False, gbuffer: bool = False, encoding: str = "linear", coverage_samples: int = 4,
           normal_maps: bool = True, renderer: Renderer | None = None,
           materials: dict[str, _StyleLike] | None = None) -> Image | Result: ...
def contact_sheet(styles: Iterable[_StyleLike] | dict[str, _StyleLike], mesh: _SceneLike = None,
                  size: Sequence[int] = (256, 256), columns: int | None = None, **render_options: Any) -> Image: ...
