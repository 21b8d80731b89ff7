"""Planes bigger than memory: lazy dask arrays rendered chunk by chunk, and Zarr v3 stores.

Every pixel of a plane depends only on its own coordinates, so a plane splits into chunks that
render independently: :func:`plane` returns a lazy :class:`dask.array.Array` whose every chunk
is one call of the core (:func:`wangnoise.render`, or a map read through a tile mapping), with
the GIL released. It runs wherever dask runs it: threads, processes, or a
``dask.distributed`` cluster of many machines. The values are those of
:func:`wangnoise.render` of the same region, bit for bit, for any chunking.

:func:`to_zarr` writes such a plane as a chunked, zstd-compressed Zarr v3 store with the
plane's parameters in its attributes (``attrs["wangnoise"]``, docs/formats.md), so that any
region can be read back or rendered again (:func:`params_from_attrs`). ``wangnoise plane ...
-o out.zarr`` writes the same kind of store from the command line.

Needs the ``dask`` extra: ``pip install 'wangnoise[dask]'`` (dask, distributed, zarr; xarray
for :func:`dataarray`).

>>> import wangnoise, wangnoise.dask
>>> a = wangnoise.dask.plane("perlin", (512, 768), chunks=256)
>>> a.shape, a.chunksize, a.dtype
((512, 768), (256, 256), dtype('float32'))
>>> bool((a.compute() == wangnoise.render("perlin", (768, 512), addressing="wang-plane")).all())
True
"""

from __future__ import annotations

import json as _json
import os as _os
import pathlib as _pathlib
import shutil as _shutil
import sys as _sys
import uuid as _uuid

import numpy as _np

try:
    import dask.array as _da
    from dask.base import tokenize as _tokenize
    from dask.highlevelgraph import HighLevelGraph as _HighLevelGraph
except ImportError as _e:  # pragma: no cover - tested by running without dask
    raise ImportError(
        "wangnoise.dask needs dask: install the extra with pip install 'wangnoise[dask]' "
        f"(dask[array], distributed, zarr, xarray); {_e}"
    ) from _e

import wangnoise as _wn
from . import _wangnoise as _core

__all__ = ["plane", "to_zarr", "open_zarr", "params_from_attrs", "rerender", "dataarray", "DEFAULT_CHUNKS", "ZSTD_LEVEL"]

#: Chunk shape (rows, columns) when none is given: 4 MiB of float32, as the CLI's 1024x1024.
DEFAULT_CHUNKS = (1024, 1024)
#: The zstd level of the chunks :func:`to_zarr` writes (the CLI's).
ZSTD_LEVEL = 3


def _shape(shape) -> tuple:
    if isinstance(shape, (int, _np.integer)) and not isinstance(shape, bool):
        shape = (int(shape), int(shape))
    try:
        h, w = (int(v) for v in shape)
        if any(isinstance(v, bool) or int(v) != v for v in shape):
            raise TypeError
    except (TypeError, ValueError):
        raise ValueError(f"invalid shape {shape!r}: expected (height, width), two whole numbers >= 1") from None
    if h < 1 or w < 1:
        raise ValueError(f"invalid shape {shape!r}: height and width must be at least 1")
    return h, w


def _origin(origin) -> tuple:
    try:
        x, y = origin
        if any(isinstance(v, bool) or int(v) != v for v in (x, y)):
            raise TypeError
        return int(x), int(y)
    except (TypeError, ValueError):
        raise ValueError(f"invalid origin {origin!r}: expected (x, y), two whole numbers of pixels") from None


def _chunks(chunks, shape) -> tuple:
    try:
        return _da.core.normalize_chunks(chunks, shape, dtype=_np.float32)
    except Exception as e:
        raise ValueError(
            f"invalid chunks {chunks!r} for shape {shape}: expected (rows, columns), an int, 'auto', "
            f"or dask's tuples of chunk sizes ({e})"
        ) from None


def _render_chunk(noise, params, x, y, w, h):
    return _core.render(noise, size=(w, h), origin=(x, y), **params)


def _map_chunk(data, meta_json, params, x, y, w, h):
    # Arrays that travelled to a worker may arrive read-only or unaligned.
    data = _np.require(data, _np.float32, ["C_CONTIGUOUS", "ALIGNED"])
    return _core.map_region(data, meta_json, size=(w, h), origin=(x, y), **params)[0]


class _Source:
    """What a plane is rendered from: a noise name with render's keywords, or a map."""

    def __init__(self, source, meta, shape, origin, params):
        h, w = shape
        x, y = origin
        if isinstance(source, str):
            if meta is not None:
                raise TypeError("plane(noise_name, ...) evaluates the noise directly and takes no meta")
            params = dict(params)
            params.setdefault("addressing", "wang-plane")
            if params["addressing"] is None:
                params["addressing"] = "wang-plane"
            self.attrs = _json.loads(_core.region_attrs(source, size=(w, h), origin=(x, y), **params))
            self.func, self.args, self.token = _render_chunk, (source, params), (source, params)
            self.data = None
        else:
            if isinstance(source, (_os.PathLike, bytes)):
                raise TypeError("plane() takes a noise name or a map array; read a map file with "
                                "plane(*wangnoise.load_map(path), ...)")
            if meta is None:
                raise TypeError("plane(map, shape, meta=...) needs the map's sidecar dict "
                                "(as returned by wangnoise.generate() or wangnoise.load_map())")
            data = _wn._real_array(source, "map", _np.float32)
            meta_json = _wn._meta_json(meta)
            if data.ndim != 2:
                raise ValueError(f"invalid map of shape {data.shape}: wangnoise.dask planes read single-channel maps")
            _, attrs = _core.map_region(data, meta_json, attrs_only=True, size=(w, h), origin=(x, y), **params)
            self.attrs = _json.loads(attrs)
            self.func, self.data = _map_chunk, data
            self.args = (meta_json, dict(params))
            self.token = (data, meta_json, params)


def plane(source, shape, *, chunks=DEFAULT_CHUNKS, origin=(0, 0), meta=None, **params):
    src = _Source(source, meta, _shape(shape), _origin(origin), params)
    return _array(src, _shape(shape), _chunks(chunks, _shape(shape)), _origin(origin))


def _array(src, shape, chunks, origin):
    x0, y0 = origin
    name = "wangnoise-plane-" + _tokenize(src.token, shape, chunks, origin)
    dsk = {}
    deps_key = None
    if src.data is not None:
        deps_key = name + "-map"
        dsk[deps_key] = src.data
    ys = _np.concatenate([[0], _np.cumsum(chunks[0])]).tolist()
    xs = _np.concatenate([[0], _np.cumsum(chunks[1])]).tolist()
    for i in range(len(chunks[0])):
        for j in range(len(chunks[1])):
            x, y, w, h = x0 + xs[j], y0 + ys[i], chunks[1][j], chunks[0][i]
            lead = (src.func, deps_key) if deps_key is not None else (src.func,)
            dsk[(name, i, j)] = (*lead, *src.args, x, y, w, h)
    graph = _HighLevelGraph.from_collections(name, dsk, dependencies=())
    return _da.Array(graph, name, chunks, dtype=_np.float32, meta=_np.empty((0, 0), _np.float32))


plane.__doc__ = """A lazy region of the plane, rendered chunk by chunk: a :class:`dask.array.Array`.

    Parameters
    ----------
    source : str or array_like
        A noise name (evaluated directly, as :func:`wangnoise.render`), or a map (as returned
        by :func:`wangnoise.generate` or :func:`wangnoise.load_map`, with ``meta``) read
        through a tile mapping, as :func:`wangnoise.plane`.
    shape : (int, int) or int
        The array's shape, ``(height, width)`` in pixels (dask's order, not the ``(x, y)`` of
        ``size`` elsewhere in wangnoise).
    chunks : (int, int), int, "auto" or tuples, default (1024, 1024)
        Chunk shape ``(rows, columns)``, as dask takes it. Only how the work is split: the
        values are the same for every chunking.
    origin : (int, int), default (0, 0)
        Plane pixel ``(x, y)`` of element ``[0, 0]`` (may be negative), as :func:`wangnoise.render`.
    meta : dict, optional
        The map's sidecar, with a map.
    **params
        With a noise name, :func:`wangnoise.render`'s keywords (``addressing`` defaults to
        ``"wang-plane"`` here; every noise, tiling and mapping parameter; ``max_memory_mib``
        applies to each chunk). With a map, ``mapping`` and ``mapping_seed``.

    The parameters and the region are checked now (``ValueError``/``TypeError`` as
    :func:`wangnoise.render` raises them, and a region that reaches beyond the exact coordinate
    range is refused), not in the workers. Element ``[r, c]`` is plane pixel
    ``(origin[0] + c, origin[1] + r)``, equal bit for bit to ``wangnoise.render(source, (1,
    1), origin=..., **params)`` there.

    Examples
    --------
    >>> a = wangnoise.dask.plane("worley", (300, 200), chunks=(128, 96), origin=(-50, 7), cell_size=8)
    >>> b = wangnoise.render("worley", (200, 300), origin=(-50, 7), addressing="wang-plane", cell_size=8)
    >>> a.numblocks, bool((a.compute() == b).all())
    ((3, 3), True)
    >>> m, meta = wangnoise.generate("perlin", tile_size=64, cell_size=16)
    >>> p = wangnoise.dask.plane(m, (256, 512), meta=meta, chunks=100, mapping="md5")
    >>> bool((p.compute() == wangnoise.plane(m, meta, tiles=(8, 4), mapping="md5")).all())
    True
    """


def _is_store(path: _pathlib.Path) -> bool:
    try:
        return _json.loads((path / "zarr.json").read_text()).get("zarr_format") == 3
    except (OSError, ValueError, AttributeError):
        return False


def _write_block(block, z=None, marker=None, block_info=None):
    if not _os.path.exists(marker):
        return _np.zeros((1, 1), _np.int8)  # the store was abandoned
    (r0, r1), (c0, c1) = block_info[0]["array-location"]
    z[r0:r1, c0:c1] = block
    return _np.ones((1, 1), _np.int8)


def _abandon(tmp: _pathlib.Path) -> None:
    """Remove a failed store's temporary folder (moved aside first, so late tasks skip it)."""
    dead = tmp.with_name(tmp.name + ".dead")
    try:
        _os.rename(tmp, dead)
    except OSError:
        dead = tmp
    _shutil.rmtree(dead, ignore_errors=True)
    # A task that checked the marker just before it went may still create a chunk folder.
    import time

    for _ in range(20):
        if not tmp.exists():
            break
        time.sleep(0.05)
        _shutil.rmtree(tmp, ignore_errors=True)


def _exchange(a: _pathlib.Path, b: _pathlib.Path) -> bool:
    """Swap two paths atomically (Linux renameat2 with RENAME_EXCHANGE); False where unavailable."""
    if not _sys.platform.startswith("linux"):
        return False
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    return renameat2(at_fdcwd, _os.fsencode(a), at_fdcwd, _os.fsencode(b), rename_exchange) == 0


def _zarr():
    try:
        import zarr
        from zarr.codecs import ZstdCodec  # noqa: F401  (zarr 3: Zarr v3 codecs)
    except ImportError as e:
        raise ImportError(
            "wangnoise.dask's Zarr stores need zarr >= 3 (Python >= 3.11): pip install 'wangnoise[dask]'; " f"{e}"
        ) from e
    return zarr


def to_zarr(path, source, shape, *, chunks=DEFAULT_CHUNKS, origin=(0, 0), meta=None, **params):
    zarr = _zarr()
    from zarr.codecs import ZstdCodec

    path = _pathlib.Path(path)
    shape, origin = _shape(shape), _origin(origin)
    chunks = _chunks(chunks, shape)
    regular = [c[0] for c in chunks]
    for axis, c in enumerate(chunks):
        if any(n != c[0] for n in c[:-1]) or c[-1] > c[0]:
            raise ValueError(
                f"invalid chunks {chunks!r}: a Zarr store needs regular chunks (all of one size along "
                f"axis {axis}, the last one no larger)"
            )
    if path.name == "":
        raise ValueError(f"invalid path {str(path)!r}: accepted: a path that ends in a name")
    if path.is_symlink() or path.is_file() or (path.is_dir() and not _is_store(path)):
        raise ValueError(
            f"invalid output {path}: it exists and is not a Zarr v3 store; accepted: a new name, or an "
            "existing Zarr v3 store (a folder with a zarr.json), which is replaced"
        )
    if not path.parent.is_dir():
        raise FileNotFoundError(f"cannot write {path}: directory {path.parent} does not exist")
    src = _Source(source, meta, shape, origin, params)
    arr = _array(src, shape, chunks, origin)
    tmp = path.with_name(f".{path.name}.{_os.getpid()}.{_uuid.uuid4().hex[:8]}.tmp")
    try:
        z = zarr.create_array(
            store=str(tmp),
            shape=shape,
            chunks=tuple(regular),
            dtype="float32",
            compressors=[ZstdCodec(level=ZSTD_LEVEL)],
            fill_value=0.0,
            attributes=src.attrs,
            dimension_names=("y", "x"),
        )
        # One dask chunk is one Zarr chunk: no locks needed. Each task writes its chunk only
        # while the store's zarr.json is in the temporary folder, so tasks still running after
        # a failure (dask does not stop them) write nothing once the folder is gone.
        marker = str(tmp / "zarr.json")
        nb = arr.numblocks
        written = _da.map_blocks(
            _write_block, arr, z=z, marker=marker, chunks=((1,) * nb[0], (1,) * nb[1]),
            dtype=_np.int8, meta=_np.empty((0, 0), _np.int8),
        ).sum().compute()
        if int(written) != nb[0] * nb[1]:
            raise RuntimeError(f"{path}: {nb[0] * nb[1] - int(written)} chunks were not written")
        if path.exists():
            if not _is_store(path):
                raise ValueError(f"invalid output {path}: it appeared while the store was written and is not a Zarr v3 store")
            if _exchange(tmp, path):
                _shutil.rmtree(tmp, ignore_errors=True)  # the old store, now under the temporary name
            else:
                old = path.with_name(f".{path.name}.{_os.getpid()}.{_uuid.uuid4().hex[:8]}.old")
                _os.rename(path, old)
                try:
                    _os.rename(tmp, path)
                finally:
                    _shutil.rmtree(old, ignore_errors=True)
        else:
            _os.rename(tmp, path)
    except BaseException:
        _abandon(tmp)
        raise
    return path


to_zarr.__doc__ = """Render a plane (as :func:`plane`) into a Zarr v3 store at ``path``.

    The store is one float32 array of ``shape`` in chunks of ``chunks`` (regular), each
    compressed with zstd at level :data:`ZSTD_LEVEL`, with dimension names ``("y", "x")`` and
    the plane's parameters in ``attrs["wangnoise"]`` (docs/formats.md): the same layout and
    attributes as ``wangnoise plane ... -o out.zarr``. The chunks render wherever dask runs
    (on a ``dask.distributed`` cluster, workers write their chunks themselves: the path must be
    on a file system they all see).

    The store is written into a hidden folder beside ``path`` and renamed into place when every
    chunk is written: a half-written store never appears under ``path``; an existing store
    there is replaced whole (on Linux swapped atomically, ``renameat2(RENAME_EXCHANGE)``, then
    removed), anything else there is refused (``ValueError``). Returns the path.

    Examples
    --------
    >>> import tempfile, os, zarr
    >>> p = wangnoise.dask.to_zarr(os.path.join(tempfile.mkdtemp(), "fbm.zarr"), "perlin", (300, 500),
    ...                            chunks=128, fractal="fbm", octaves=3, seed=4)
    >>> z = zarr.open_array(p, mode="r")
    >>> z.shape, z.chunks, z.attrs["wangnoise"]["noise"]["fractal"]["octaves"]
    ((300, 500), (128, 128), 3)
    >>> noise, params = wangnoise.dask.params_from_attrs(z.attrs)
    >>> bool((z[:] == wangnoise.render(noise, (500, 300), **params)).all())
    True
    """


def open_zarr(path):
    """A store's array (lazy, one dask chunk per Zarr chunk) and its ``wangnoise`` attributes.

    >>> import tempfile, os
    >>> p = wangnoise.dask.to_zarr(os.path.join(tempfile.mkdtemp(), "w.zarr"), "worley", 200, chunks=64)
    >>> a, attrs = wangnoise.dask.open_zarr(p)
    >>> a.chunksize, attrs["noise"]["kind"], attrs["origin"]
    ((64, 64), 'worley', [0, 0])
    """
    z = _zarr().open_array(str(path), mode="r")
    attrs = dict(z.attrs).get("wangnoise")
    if not isinstance(attrs, dict) or attrs.get("format") != "wangnoise-zarr":
        raise ValueError(f"{path}: not a wangnoise store (its attributes have no wangnoise object)")
    return _da.from_zarr(z), attrs


def params_from_attrs(attrs) -> tuple:
    """The noise and the keywords that render a store again: ``(noise, params)``.

    ``attrs`` is a store's attributes (``zarr.open_array(p).attrs``) or their ``wangnoise``
    object. ``wangnoise.render(noise, (w, h), **params)`` renders the store's top-left
    ``h x w`` pixels and ``plane(noise, shape, **params)`` the whole store; ``params`` holds
    the ``origin``, the ``addressing`` and every noise, tiling and mapping parameter
    (:func:`rerender` renders any region of the store). A store read from a map (``attrs["map"]`` set)
    renders again the same when the map held the noise's own float values (NPY, EXR; the
    invariant "map equals plane"), not when it was quantised to PNG.
    """
    a = attrs.get("wangnoise", attrs) if isinstance(attrs, dict) or hasattr(attrs, "get") else None
    if a is None or a.get("format") != "wangnoise-zarr":
        raise ValueError("not a wangnoise store's attributes: expected an object with format 'wangnoise-zarr'")
    if int(a.get("version", 0)) > 1:
        raise ValueError(f"wangnoise store attributes of version {a['version']}: this package reads version 1")
    noise, params = _wn._noise_params(a["noise"], a["noise"]["fractal"], a["cell_size"], a["seed"])
    params.update(
        addressing=a["addressing"],
        origin=tuple(a["origin"]),
    )
    for key in ("colors", "tile_size", "band", "mapping", "mapping_seed"):
        if key in a:
            params[key] = a[key]
    return noise, params


def rerender(attrs, rows, cols):
    """Render the region ``[rows, cols]`` of a store again from its attributes (numpy).

    ``rows`` and ``cols`` are slices (or ``(start, stop)`` pairs) of the store's array; the
    result equals ``zarr.open_array(p)[rows, cols]`` bit for bit.

    >>> import tempfile, os, zarr
    >>> p = wangnoise.dask.to_zarr(os.path.join(tempfile.mkdtemp(), "g.zarr"), "gabor", (200, 300), chunks=64)
    >>> z = zarr.open_array(p, mode="r")
    >>> bool((wangnoise.dask.rerender(z.attrs, slice(70, 130), slice(10, 250)) == z[70:130, 10:250]).all())
    True
    """
    noise, params = params_from_attrs(attrs)
    (r0, r1), (c0, c1) = (_span(rows, "rows"), _span(cols, "cols"))
    x, y = params.pop("origin")
    return _wn.render(noise, (c1 - c0, r1 - r0), origin=(x + c0, y + r0), **params)


def _span(s, name) -> tuple:
    if isinstance(s, slice):
        if s.step not in (None, 1) or s.start is None or s.stop is None:
            raise ValueError(f"invalid {name} {s!r}: expected slice(start, stop) with both given and no step")
        s = (s.start, s.stop)
    try:
        a, b = (int(v) for v in s)
    except (TypeError, ValueError):
        raise ValueError(f"invalid {name} {s!r}: expected slice(start, stop) or (start, stop)") from None
    if not 0 <= a <= b:
        raise ValueError(f"invalid {name} {s!r}: expected 0 <= start <= stop")
    return a, b


def dataarray(source, shape, *, chunks=DEFAULT_CHUNKS, origin=(0, 0), meta=None, **params):
    """:func:`plane` as an :class:`xarray.DataArray` with pixel coordinates.

    Dimensions ``("y", "x")``; coordinate ``x`` of column ``c`` is the plane pixel
    ``origin[0] + c`` (the pixel's sample point is ``x + 0.5``), likewise ``y``; the
    ``wangnoise`` attributes of a store are its ``attrs``. Needs xarray.

    >>> d = wangnoise.dask.dataarray("perlin", (64, 96), origin=(1000, -20), chunks=32)
    >>> d.dims, int(d.x[0]), int(d.y[-1]), d.attrs["addressing"]
    (('y', 'x'), 1000, 43, 'wang-plane')
    >>> float(d.sel(x=1010, y=-3)) == float(wangnoise.render("perlin", 1, origin=(1010, -3), addressing="wang-plane")[0, 0])
    True
    """
    try:
        import xarray as xr
    except ImportError as e:
        raise ImportError("wangnoise.dask.dataarray needs xarray: pip install 'wangnoise[dask]'") from e
    shape, origin = _shape(shape), _origin(origin)
    src = _Source(source, meta, shape, origin, params)
    arr = _array(src, shape, _chunks(chunks, shape), origin)
    coords = {"y": _np.arange(shape[0], dtype=_np.int64) + origin[1], "x": _np.arange(shape[1], dtype=_np.int64) + origin[0]}
    return xr.DataArray(arr, dims=("y", "x"), coords=coords, attrs=src.attrs["wangnoise"])
