"""Type stubs of the wangnoise package (the runtime functions take these as keyword arguments)."""

import os
import pathlib
from typing import Any, Literal, Mapping, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

__version__: str
NOISES: Tuple[str, ...]
FORMATS: Tuple[str, ...]

Noise = Literal["perlin", "perlin-xor", "olano", "gabor", "gabor-isotropic", "worley", "better-gradient"]
Fractal = Literal["none", "fbm", "turbulence"]
Table = Literal["seeded", "reference"]
# The Perlin family's 2D gradient set; "cube" is the default with table="reference".
Gradients = Literal["isotropic", "cube"]
Metric = Literal["euclidean", "manhattan", "chebyshev"]
Output = Literal["f1", "f2", "f3", "f4", "f2-f1", "cell-id"]
Format = Literal["png8", "png16", "exr", "npy"]
Pair = Union[int, Tuple[int, int], Sequence[int]]
Meta = dict[str, Any]
F32 = npt.NDArray[np.float32]
PathLike = Union[str, os.PathLike[str]]

def generate(
    noise: Noise,
    *,
    cell_size: int = 16,
    seed: int = 0,
    fractal: Fractal = "none",
    octaves: int = 4,
    lacunarity: int = 2,
    gain: float = 0.5,
    table: Table = "seeded",
    gradients: Gradients = "isotropic",
    modulus: int = ...,
    magnitude: float = 1.0,
    a: Optional[float] = None,
    f0: float = 0.0625,
    omega0: float = ...,
    impulses: float = 64.0,
    points: float = 2.0,
    poisson: bool = True,
    metric: Metric = "euclidean",
    output: Output = "f1",
    colors: int = 2,
    tile_size: int = 128,
    band: Optional[int] = None,
    format: Format = "npy",
    range: Literal["nominal", "measured"] = "nominal",
    path: Literal["optimized", "default"] = "optimized",
    max_memory_mib: int = 4096,
) -> Tuple[F32, Meta]: ...
@overload
def plane(
    source: Noise,
    meta: None = None,
    *,
    tiles: Pair = (8, 8),
    origin: Pair = (0, 0),
    mapping: str = "pcg",
    mapping_seed: Optional[int] = None,
    max_memory_mib: int = 4096,
    cell_size: int = 16,
    seed: int = 0,
    fractal: Fractal = "none",
    octaves: int = 4,
    lacunarity: int = 2,
    gain: float = 0.5,
    table: Table = "seeded",
    gradients: Gradients = "isotropic",
    modulus: int = ...,
    magnitude: float = 1.0,
    a: Optional[float] = None,
    f0: float = 0.0625,
    omega0: float = ...,
    impulses: float = 64.0,
    points: float = 2.0,
    poisson: bool = True,
    metric: Metric = "euclidean",
    output: Output = "f1",
    colors: int = 2,
    tile_size: int = 128,
    band: Optional[int] = None,
) -> F32: ...
@overload
def plane(
    source: npt.ArrayLike,
    meta: Mapping[str, Any],
    *,
    tiles: Pair = (8, 8),
    origin: Pair = (0, 0),
    mapping: str = "pcg",
    mapping_seed: Optional[int] = None,
    max_memory_mib: int = 4096,
) -> F32: ...
def render(
    noise: Noise,
    size: Pair,
    *,
    origin: Pair = (0, 0),
    addressing: str = "unbounded",
    cell_size: int = 16,
    seed: int = 0,
    fractal: Fractal = "none",
    octaves: int = 4,
    lacunarity: int = 2,
    gain: float = 0.5,
    table: Table = "seeded",
    gradients: Gradients = "isotropic",
    modulus: int = ...,
    magnitude: float = 1.0,
    a: Optional[float] = None,
    f0: float = 0.0625,
    omega0: float = ...,
    impulses: float = 64.0,
    points: float = 2.0,
    poisson: bool = True,
    metric: Metric = "euclidean",
    output: Output = "f1",
    colors: int = 2,
    tile_size: int = 128,
    band: Optional[int] = None,
    mapping: str = "pcg",
    mapping_seed: Optional[int] = None,
    path: Literal["optimized", "default"] = "optimized",
    max_memory_mib: int = 4096,
) -> F32: ...
def sample(
    noise: Noise,
    *coords: npt.ArrayLike,
    addressing: str = "unbounded",
    cell_size: int = 16,
    seed: int = 0,
    fractal: Fractal = "none",
    octaves: int = 4,
    lacunarity: int = 2,
    gain: float = 0.5,
    table: Table = "seeded",
    gradients: Gradients = "isotropic",
    modulus: int = ...,
    magnitude: float = 1.0,
    a: Optional[float] = None,
    f0: float = 0.0625,
    omega0: float = ...,
    impulses: float = 64.0,
    points: float = 2.0,
    poisson: bool = True,
    metric: Metric = "euclidean",
    output: Output = "f1",
    colors: int = 2,
    tile_size: int = 128,
    band: Optional[int] = None,
    mapping: str = "pcg",
    mapping_seed: Optional[int] = None,
) -> Union[F32, np.float32]: ...
def tile_edges(
    meta: Optional[Mapping[str, Any]] = None,
    *,
    tiles: Pair = (8, 8),
    origin: Pair = (0, 0),
    colors: int = 2,
    seed: int = 0,
    mapping: str = "pcg",
    mapping_seed: Optional[int] = None,
) -> npt.NDArray[np.uint32]: ...
def load_map(path: PathLike, max_memory_mib: int = 4096) -> Tuple[F32, Meta]: ...
def save_map(path: PathLike, map: npt.ArrayLike, meta: Mapping[str, Any], format: Optional[Format] = None) -> pathlib.Path: ...
def noise_defaults(noise: Noise) -> dict[str, Any]: ...
def params_from_meta(meta: Mapping[str, Any]) -> Tuple[str, dict[str, Any]]: ...
def set_num_threads(n: Optional[int] = None) -> None: ...
def get_num_threads() -> int: ...
