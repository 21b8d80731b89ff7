"""Type stubs of wangnoise.dask (needs the dask extra: pip install 'wangnoise[dask]')."""

import os
import pathlib
from typing import Any, Literal, Mapping, Optional, Tuple, Union

import dask.array
import numpy as np
import numpy.typing as npt

from . import Pair, PathLike

DEFAULT_CHUNKS: Tuple[int, int]
ZSTD_LEVEL: int

Shape = Union[int, Tuple[int, int]]
Chunks = Union[int, Tuple[int, int], Literal["auto"], Tuple[Tuple[int, ...], Tuple[int, ...]]]
Span = Union[slice, Tuple[int, int]]

# **params: with a noise name, wangnoise.render's keywords (addressing defaults to
# "wang-plane"); with a map, mapping and mapping_seed.
def plane(
    source: Union[str, npt.ArrayLike],
    shape: Shape,
    *,
    chunks: Chunks = (1024, 1024),
    origin: Pair = (0, 0),
    meta: Optional[Mapping[str, Any]] = None,
    **params: Any,
) -> dask.array.Array: ...
def to_zarr(
    path: PathLike,
    source: Union[str, npt.ArrayLike],
    shape: Shape,
    *,
    chunks: Chunks = (1024, 1024),
    origin: Pair = (0, 0),
    meta: Optional[Mapping[str, Any]] = None,
    **params: Any,
) -> pathlib.Path: ...
def open_zarr(path: PathLike) -> Tuple[dask.array.Array, dict[str, Any]]: ...
def params_from_attrs(attrs: Mapping[str, Any]) -> Tuple[str, dict[str, Any]]: ...
def rerender(attrs: Mapping[str, Any], rows: Span, cols: Span) -> npt.NDArray[np.float32]: ...
def dataarray(
    source: Union[str, npt.ArrayLike],
    shape: Shape,
    *,
    chunks: Chunks = (1024, 1024),
    origin: Pair = (0, 0),
    meta: Optional[Mapping[str, Any]] = None,
    **params: Any,
) -> Any: ...
