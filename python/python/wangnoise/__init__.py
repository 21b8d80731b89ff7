"""Non-periodic procedural noise from Wang tile maps (Kirillov 2018), as numpy arrays.

A noise function writes the complete set of ``colors**4`` Wang tiles into one small map, and
a cheap hash (the *tile mapping*) lays those tiles on the infinite plane without repeating.
This package is a thin layer over the ``wangnoise`` Rust core, the same code as the
``wangnoise`` command line tool: same parameters, same defaults, same numbers, same files.

A non-repeating texture in three lines:

>>> import wangnoise
>>> tiles, meta = wangnoise.generate("perlin", fractal="fbm", octaves=4, cell_size=32)
>>> texture = wangnoise.plane(tiles, meta, tiles=(8, 4))     # 1024 x 512 pixels, never repeating
>>> texture.shape, texture.dtype
((512, 1024), dtype('float32'))

Conventions (as in the CLI and docs/design.md): coordinates are in pixels, ``(x, y)`` with ``y``
growing downward, and pixel ``(px, py)`` samples the noise at ``(px + 0.5, py + 0.5)``; pairs
such as ``tiles``, ``size`` and ``origin`` are ``(x, y)`` / ``(width, height)``; returned images
are indexed ``[y, x]``. Parameters have the CLI's names with ``_`` for ``-`` (``cell_size`` for
``--cell-size``); a noise's own parameters have the names of its sidecar fields (see
:func:`noise_defaults`). Bad values raise :class:`ValueError` with the CLI's messages; a
parameter that does not apply raises :class:`TypeError`. All computation releases the GIL.
"""

from __future__ import annotations

import json as _json
import os as _os
import pathlib as _pathlib

import numpy as _np

from . import _wangnoise as _core

__all__ = [
    "generate",
    "plane",
    "render",
    "sample",
    "volume",
    "cube_map",
    "load_cube_map",
    "tile_edges",
    "load_map",
    "save_map",
    "noise_defaults",
    "params_from_meta",
    "set_num_threads",
    "get_num_threads",
    "NOISES",
    "FORMATS",
    "__version__",
]

__version__: str = _core.__version__
#: The noise names every function accepts.
NOISES: tuple = _core.NOISES
#: The map file formats: ``png8``, ``png16`` (quantised over the sidecar's value range),
#: ``exr`` and ``npy`` (raw float32).
FORMATS: tuple = _core.FORMATS

_NOISE_PARAMS_DOC = """
    Noise parameters (keyword-only; the CLI's defaults apply to those not given):

    cell_size : int, default 16
        Lattice spacing / grid cell of the first octave, in pixels.
    seed : int, default 0
        Seed of the noise (0 to 2**32 - 1).
    fractal : {"none", "fbm", "turbulence"}, default "none"
        How octaves combine.
    octaves : int, default 4
        Number of octaves (with fractal "fbm" or "turbulence").
    lacunarity : int, default 2
        Cell-size ratio between octaves (a whole number).
    gain : float, default 0.5
        Amplitude ratio between octaves.
    table : {"seeded", "reference"}   (perlin)
    modulus : int                      (olano)
    magnitude, a, f0, omega0, impulses : float   (gabor; gabor-isotropic has no omega0)
    points : float, poisson : bool, metric : str, output : str   (worley)
        See :func:`noise_defaults` for each noise's parameters and defaults.
"""

_TILING_DOC = """
    colors : int, default 2
        Edge colors K (the map holds K**4 tiles in a K**2 x K**2 grid).
    tile_size : int, default 128
        Tile side in pixels (a multiple of the cell size).
    band : int, optional
        Band width in cells along each edge (default: the least the noise needs).
    variants : int, default 1
        Tile variants V (1 to 64): the map holds V copies of the tile set side by side (its
        width is V times its height), alike on their edges and corners, different inside.
"""

_MAPPING_DOC = """
    mapping : str, default "pcg"
        Tile mapping: pcg, md5, perm:N, bbs[:OFFSET:MODULUS], stochastic[:WxH].
    mapping_seed : int, optional
        Seed of the tile mapping (default: the noise seed, or the map's seed).
"""


def _doc(template: str) -> str:
    return (
        template.replace("{NOISE_PARAMS}", _NOISE_PARAMS_DOC.strip("\n"))
        .replace("{TILING}", _TILING_DOC.strip("\n"))
        .replace("{MAPPING}", _MAPPING_DOC.strip("\n"))
    )


def _meta_json(meta) -> str:
    if not isinstance(meta, dict):
        raise TypeError(f"meta must be a dict (a map's sidecar), not {type(meta).__name__}")

    def default(o):
        if isinstance(o, _np.generic):
            return o.item()
        raise TypeError(f"sidecar value {o!r} of type {type(o).__name__} is not JSON")

    return _json.dumps(meta, default=default, allow_nan=False)


def _real_array(a, name: str, dtype) -> _np.ndarray:
    arr = _np.asarray(a)
    if arr.dtype.kind not in "fiu":
        raise TypeError(f"{name} must be an array of real numbers (float32 or float64), not dtype {arr.dtype}")
    return _np.ascontiguousarray(arr, dtype=dtype)


def generate(noise: str, **params):
    data, meta = _core.generate(noise, **params)
    return data, _json.loads(meta)


generate.__doc__ = _doc(
    """Generate a Wang map: all ``colors**4`` tiles in Wei's layout, and its sidecar.

    Returns ``(map, meta)``: a float32 array of shape ``(S, S)`` with ``S = colors**2 *
    tile_size``, and a dict equal to the JSON sidecar the CLI's ``wangnoise generate`` writes
    for the same parameters (less its ``image`` field, which names a file; :func:`save_map`
    adds it).

    Parameters
    ----------
    noise : str
        One of :data:`NOISES`: perlin, perlin-xor, perlin-hash, olano, gabor, gabor-isotropic, worley,
        better-gradient.
{NOISE_PARAMS}
{TILING}
    format : {"npy", "exr", "png16", "png8"}, default "npy"
        The encoding recorded in ``meta["value"]`` (:func:`save_map` sets it from the file name).
    range : {"nominal", "measured"}, default "nominal"
        The value range recorded in ``meta["value"]`` (PNG quantises over it): the noise's
        documented range, or the map's measured min and max.
    path : {"optimized", "default"}, default "optimized"
        Which implementation fills the map (both give identical output).
    max_memory_mib : int, default 4096
        Refuse maps whose memory estimate exceeds this.

    Examples
    --------
    >>> m, meta = wangnoise.generate("perlin", cell_size=16, tile_size=64, seed=7)
    >>> m.shape, m.dtype, meta["width"], len(meta["tiles"])
    ((256, 256), dtype('float32'), 256, 16)
    >>> meta["noise"]["kind"], meta["noise"]["fractal"]["mode"]
    ('perlin', 'none')
    >>> g, _ = wangnoise.generate("gabor", f0=0.05, omega0=0.5, cell_size=16, tile_size=32, colors=3)
    >>> g.shape
    (288, 288)
    """
)


def plane(source, meta=None, **params):
    if isinstance(source, str):
        if meta is not None:
            raise TypeError("plane(noise_name, ...) evaluates the noise directly and takes no meta; "
                            "pass a map array with its meta to read a map")
        return _core.plane(source, **params)
    if isinstance(source, (_os.PathLike, bytes)):
        raise TypeError("plane() takes a noise name or a map array; read a map file with "
                        "plane(*wangnoise.load_map(path), ...)")
    if meta is None:
        raise TypeError("plane(map, meta, ...) needs the map's sidecar dict as meta "
                        "(as returned by generate() or load_map())")
    arr = _real_array(source, "map", _np.float32)
    return _core.plane_from_map(arr, _meta_json(meta), **params)


plane.__doc__ = _doc(
    """A region of the infinite non-periodic plane: from a map, or evaluated directly.

    ``plane(map, meta, ...)`` lays the tiles of a map (as returned by :func:`generate` or
    :func:`load_map`) through a tile mapping, nearest pixel, like ``wangnoise plane --from``.
    ``plane(noise, ...)`` evaluates the noise directly with Wang-plane addressing, like
    ``wangnoise plane NOISE``. Both give the same numbers for the same parameters (the
    project's invariant "map equals plane").

    Parameters
    ----------
    source : str or array_like
        A noise name, or a map of shape (S, S) or (S, S, 3).
    meta : dict, optional
        The map's sidecar (with a map only).
    tiles : (int, int) or int, default (8, 8)
        Region size in tiles, (width, height).
    origin : (int, int), default (0, 0)
        Tile coordinates (tx, ty) of the region's top-left tile (may be negative).
{MAPPING}
    max_memory_mib : int, default 4096
        Refuse regions whose memory estimate exceeds this.

    With a noise name, also the noise and tiling parameters of :func:`generate`:

{NOISE_PARAMS}
{TILING}

    Returns
    -------
    numpy.ndarray
        float32, shape ``(tiles[1] * tile_size, tiles[0] * tile_size)`` (plus the map's
        channel axis, if it has one).

    Examples
    --------
    >>> m, meta = wangnoise.generate("perlin-xor", cell_size=8, tile_size=32)
    >>> a = wangnoise.plane(m, meta, tiles=(6, 3), origin=(-2, 5), mapping="md5")
    >>> b = wangnoise.plane("perlin-xor", cell_size=8, tile_size=32, tiles=(6, 3), origin=(-2, 5), mapping="md5")
    >>> a.shape, bool((a == b).all())
    ((96, 192), True)
    """
)


def render(noise: str, size, **params):
    return _core.render(noise, size=size, **params)


render.__doc__ = _doc(
    """A region of pixels under any addressing: unbounded, periodic, the Wang map or the plane.

    Parameters
    ----------
    noise : str
        One of :data:`NOISES`.
    size : (int, int) or int
        Region size in pixels, (width, height).
    origin : (int, int), default (0, 0)
        Plane pixel (x, y) of the region's top-left pixel.
    addressing : str, default "unbounded"
        unbounded, periodic:P (repeats every P pixels), wang-map, wang-plane.
{NOISE_PARAMS}

    With addressing wang-map or wang-plane, also:

{TILING}

    With addressing wang-plane, also:

{MAPPING}
    path : {"optimized", "default"}, default "optimized"
        Which implementation fills the pixels (identical output).
    max_memory_mib : int, default 4096

    Returns
    -------
    numpy.ndarray
        float32, shape ``(size[1], size[0])``.

    Examples
    --------
    >>> p = wangnoise.render("perlin", (256, 128), addressing="periodic:128", cell_size=16)
    >>> p.shape, bool((p[:, :128] == p[:, 128:]).all())
    ((128, 256), True)
    >>> m, meta = wangnoise.generate("worley", cell_size=8, tile_size=40)
    >>> bool((wangnoise.render("worley", 160, addressing="wang-map", cell_size=8, tile_size=40) == m).all())
    True
    """
)


def sample(noise: str, *coords, **params):
    if len(coords) == 1:
        pts = _np.asarray(coords[0])
        if pts.dtype.kind not in "fiu":
            raise TypeError(f"points must be an array of real numbers (float32 or float64), not dtype {pts.dtype}")
        if pts.ndim == 0 or pts.shape[-1] not in (2, 3):
            raise ValueError(
                f"invalid points of shape {pts.shape}: expected an array of shape (..., 2) or (..., 3), "
                "or separate x, y[, z] arrays"
            )
        comps = [pts[..., i] for i in range(pts.shape[-1])]
    elif len(coords) in (2, 3):
        comps = []
        for c, name in zip(coords, "xyz"):
            a = _np.asarray(c)
            if a.dtype.kind not in "fiu":
                raise TypeError(f"{name} must be an array of real numbers (float32 or float64), not dtype {a.dtype}")
            comps.append(a)
        try:
            comps = _np.broadcast_arrays(*comps)
        except ValueError:
            shapes = ", ".join(str(c.shape) for c in comps)
            raise ValueError(f"coordinate arrays of shapes {shapes} do not broadcast together") from None
    else:
        raise TypeError(
            f"sample() takes points (an array of shape (..., 2) or (..., 3)) or separate x, y[, z] arrays; "
            f"got {len(coords)} coordinate arguments"
        )
    # Read in place by the core (any strides, 0 where broadcast); other dtypes become float64.
    comps = [c if c.dtype in _NATIVE_FLOATS else c.astype(_np.float64) for c in comps]
    z = comps[2] if len(comps) == 3 else None
    out = _core.sample(noise, comps[0], comps[1], z, **params)
    return out[()] if out.ndim == 0 else out


_NATIVE_FLOATS = (_np.dtype("=f4"), _np.dtype("=f8"))


sample.__doc__ = _doc(
    """Evaluate a noise at points: any shape, numpy broadcasting, float32 or float64 in.

    ``sample(noise, points)`` takes an array of shape ``(..., 2)`` or ``(..., 3)``;
    ``sample(noise, x, y)`` and ``sample(noise, x, y, z)`` take coordinate arrays that
    broadcast together. Points are in pixels (the lattice spacing is ``cell_size`` pixels);
    a map's pixel ``(px, py)`` is the point ``(px + 0.5, py + 0.5)``. 3D points: perlin, perlin-hash,
    perlin-xor, olano, better-gradient and worley, under every addressing: wang-map reads the
    cube map, wang-plane the infinite Wang solid laid by ``mapping`` (pcg, md5 or perm:N), as
    :func:`volume` (whose voxel ``(x, y, z)`` is the point at its centre).

    Parameters
    ----------
    noise : str
        One of :data:`NOISES`.
    *coords : array_like
        ``points``, or ``x, y[, z]``.
    addressing : str, default "unbounded"
        unbounded, periodic:P, wang-map, wang-plane.
{NOISE_PARAMS}

    With addressing wang-map or wang-plane, also:

{TILING}

    With addressing wang-plane, also:

{MAPPING}

    Returns
    -------
    numpy.ndarray or numpy.float32
        float32 values of the broadcast shape (a scalar for scalar input).

    Examples
    --------
    >>> import numpy as np
    >>> xs, ys = np.meshgrid(np.arange(64) + 0.5, np.arange(32) + 0.5)
    >>> v = wangnoise.sample("perlin", xs, ys, cell_size=8)
    >>> v.shape, v.dtype
    ((32, 64), dtype('float32'))
    >>> bool((v == wangnoise.render("perlin", (64, 32), cell_size=8)).all())
    True
    >>> wangnoise.sample("perlin", [[1.5, 2.5, 3.5]], table="reference", cell_size=1).shape
    (1,)
    >>> float(wangnoise.sample("olano", 10.0, 20.0, addressing="wang-plane", mapping="md5")) == float(
    ...     wangnoise.sample("olano", [10.0, 20.0], addressing="wang-plane", mapping="md5"))
    True
    """
)


def volume(noise: str, **params):
    return _core.volume(noise, **params)


volume.__doc__ = _doc(
    """A block of solid noise: ``cubes`` Wang cubes from cube ``origin`` of the infinite Wang
    solid (the CLI's ``wangnoise volume``), or of the cube map, unbounded or periodic space.

    Returns a float32 array of shape ``(z, y, x)``, ``cubes * tile_size`` voxels along each axis.

    Parameters
    ----------
    noise : str
        perlin, perlin-xor, perlin-hash, olano, better-gradient or worley (the noises with a 3D form).
    cubes : (int, int, int), default (2, 2, 2)
        Block size in cubes along x, y, z.
    origin : (int, int, int), default (0, 0, 0)
        Cube coordinates of the block's first cube (may be negative).
    addressing : str, default "wang-solid"
        wang-solid (laid by ``mapping``), wang-map (the cube map, a torus), unbounded,
        periodic:P (P voxels).
{NOISE_PARAMS}
    colors : int, default 2
        Face colors K (the cube map holds K**6 cubes).
    tile_size : int, default 32
        Cube side in voxels (a multiple of the cell size).
    band : int, optional
        Band width in cells along each face (default: the least the noise needs).
    mapping : str, default "pcg"
        Cube mapping (wang-solid only): pcg, md5 or perm:N.
    mapping_seed : int, optional
        Seed of the cube mapping (default: the noise seed).
    max_memory_mib : int, default 4096
        Refuse volumes whose memory estimate (8 bytes a voxel) exceeds this.

    Examples
    --------
    >>> v = wangnoise.volume("perlin", cubes=(2, 2, 1), tile_size=16, cell_size=4, mapping="md5")
    >>> v.shape, v.dtype
    ((16, 32, 32), dtype('float32'))
    >>> p = wangnoise.sample("perlin", 5.5, 7.5, 3.5, addressing="wang-plane", tile_size=16, cell_size=4,
    ...                      mapping="md5")
    >>> bool(p == v[3, 7, 5])
    True
    """
)


def cube_map(noise: str, **params):
    data, meta = _core.cube_map(noise, **params)
    meta = _json.loads(meta)
    # A sidecar names its volume file and its CRC; an array in memory has neither.
    meta.pop("image", None)
    meta.pop("image_crc32", None)
    return data, meta


cube_map.__doc__ = _doc(
    """The cube map: all ``colors**6`` Wang cubes in Wei's layout on every axis, and its
    sidecar (the CLI's ``wangnoise cube-map``; docs/formats.md, "Cube maps").

    Returns ``(map, meta)``: a float32 array of shape ``(S, S, S)`` (z, y, x) with ``S =
    colors**2 * tile_size``, and a dict equal to the sidecar the CLI writes, less its ``image``
    and ``image_crc32`` fields (which describe a file). Cube ``meta["cubes"][i]`` with faces
    ``[W, E, N, S, F, B]`` lies at ``at = [col, row, layer]``: voxels
    ``map[layer*T:(layer+1)*T, row*T:(row+1)*T, col*T:(col+1)*T]`` with ``T = tile_size``.

    Parameters
    ----------
    noise : str
        perlin, perlin-xor, perlin-hash, olano, better-gradient or worley.
{NOISE_PARAMS}
    colors : int, default 2
        Face colors K.
    tile_size : int, default 32
        Cube side in voxels (a multiple of the cell size).
    band : int, optional
        Band width in cells along each face.
    max_memory_mib : int, default 4096
        Refuse maps whose memory estimate (8 bytes a voxel) exceeds this.

    Examples
    --------
    >>> m, meta = wangnoise.cube_map("perlin", tile_size=8, cell_size=4)
    >>> m.shape, len(meta["cubes"]), meta["layout"]
    ((32, 32, 32), 64, 'wei2004-3d')
    """
)


def load_cube_map(path, max_memory_mib=4096):
    """Read a cube map that ``wangnoise cube-map`` wrote (give its ``.json`` sidecar or its
    ``.npy``).

    Returns ``(map, meta)``: float32 of shape ``(S, S, S)`` (z, y, x) and the sidecar as a dict
    (docs/formats.md, "Cube maps"); the volume is checked against the sidecar (its size and the
    CRC-32 it records). Raises :class:`FileNotFoundError` for missing files and
    :class:`ValueError` for files that are not what their sidecar says, or whose reading would
    need more than ``max_memory_mib`` MiB.

    >>> m, meta = wangnoise.cube_map("perlin", tile_size=8, cell_size=4)
    >>> meta["side"], meta["cubes"][1]
    (32, {'at': [1, 0, 0], 'faces': [0, 1, 0, 0, 0, 0]})
    """
    data, meta = _core.load_cube_map(_os.fspath(path), max_memory_mib)
    return data, _json.loads(meta)


def tile_edges(meta=None, **params):
    if meta is not None:
        for key in ("colors", "seed", "tiles_kind"):
            if key in params:
                raise TypeError(f"{key} cannot be used with meta: the map's sidecar fixes it")
        if not isinstance(meta, dict):
            raise TypeError(f"meta must be a dict (a map's sidecar), not {type(meta).__name__}")
        _core.check_sidecar(_meta_json(meta))
        params = dict(params, colors=meta["colors"], seed=meta["seed"], tiles_kind=meta.get("tile_kind", "edge"))
    return _core.tile_edges(**params)


tile_edges.__doc__ = _doc(
    """The edge colors of the tiles a tile mapping lays on a region of the plane.

    Returns a uint32 array of shape ``(tiles[1], tiles[0], 4)``: for each tile its west, east,
    north and south edge colors. Neighbouring tiles agree: ``e[:, :-1] == w[:, 1:]`` and
    ``s[:-1] == n[1:]``. Useful to draw seams, or to look tiles up in the sidecar's ``tiles``.
    With corner tiles an edge's color is the pair of its corner colors ``a * colors + b``, as in
    the sidecar.

    Parameters
    ----------
    meta : dict, optional
        A map's sidecar: takes ``colors``, ``seed`` and the tile kind from it.
    tiles : (int, int) or int, default (8, 8)
    origin : (int, int), default (0, 0)
    colors : int, default 2
    seed : int, default 0
        The noise seed (the mapping's default seed, as in :func:`plane`).
    tiles_kind : {"edge", "corner"}, default "edge"
{MAPPING}

    Examples
    --------
    >>> e = wangnoise.tile_edges(tiles=(5, 4), mapping="perm:16", seed=3)
    >>> e.shape, bool((e[:, :-1, 1] == e[:, 1:, 0]).all()), bool((e[:-1, :, 3] == e[1:, :, 2]).all())
    ((4, 5, 4), True, True)
    """
)


def load_map(path, max_memory_mib=4096):
    """Read a map and its sidecar (give either the ``.json`` sidecar or the image).

    Returns ``(map, meta)``: float32 of shape (height, width) or (height, width, 3), and the
    sidecar as a dict (exactly the JSON file's content). PNG levels are turned back into values
    over the sidecar's ``value`` range. Reads the files the CLI writes and :func:`save_map`
    writes, and checks the image against the sidecar.

    Raises :class:`FileNotFoundError` for missing files and :class:`ValueError` for files
    that are not what their sidecar says, or whose reading would need more than
    ``max_memory_mib`` MiB (checked from the headers before any pixel is decoded).

    >>> import tempfile, os
    >>> m, meta = wangnoise.generate("perlin", tile_size=32, cell_size=8)
    >>> d = tempfile.mkdtemp()
    >>> side = wangnoise.save_map(os.path.join(d, "perlin.exr"), m, meta)
    >>> m2, meta2 = wangnoise.load_map(side)
    >>> bool((m2 == m).all()), meta2["value"]["encoding"], meta2["image"]
    (True, 'exr-f32', 'perlin.exr')
    """
    data, meta = _core.load_map(_os.fspath(path), max_memory_mib)
    return data, _json.loads(meta)


def save_map(path, map, meta, format=None):
    """Write a map and its sidecar (same stem, ``.json``), atomically.

    The format comes from ``format`` (png8, png16, exr, npy) or from the file name (``.png``
    means 16-bit, as in the CLI); it sets the sidecar's ``value.encoding``. PNG quantises over
    ``meta["value"]["min"]`` to ``["max"]``. The written sidecar is ``meta`` with ``image``
    (the image's file name), ``channels`` and the encoding filled in, so files written here
    are read by the CLI (``wangnoise plane --from``) and vice versa.

    Returns the sidecar's path (:class:`pathlib.Path`).

    >>> import tempfile, os
    >>> m, meta = wangnoise.generate("olano", tile_size=32, cell_size=8)
    >>> p = wangnoise.save_map(os.path.join(tempfile.mkdtemp(), "olano.png"), m, meta)
    >>> p.name, float(abs(wangnoise.load_map(p)[0] - m).max()) < 2 / 65535
    ('olano.json', True)
    """
    arr = _real_array(map, "map", _np.float32)
    return _pathlib.Path(_core.save_map(_os.fspath(path), arr, _meta_json(meta), format))


def noise_defaults(noise: str) -> dict:
    """The parameters of a noise and their defaults (the sidecar ``noise`` fields).

    >>> wangnoise.noise_defaults("perlin")
    {'gradients': 'isotropic', 'table': 'seeded'}
    >>> sorted(wangnoise.noise_defaults("worley"))
    ['metric', 'output', 'points', 'poisson']
    """
    return _json.loads(_core.noise_defaults(noise))


def _noise_params(noise_obj, fractal, cell_size, seed):
    """A noise's name and keyword arguments from its recorded ``noise`` object (its ``kind``,
    parameters and, ignored here, ``fractal``), its fractal object, cell size and seed."""
    kind = {k: v for k, v in noise_obj.items() if k != "fractal"}
    noise = kind.pop("kind")
    params = {key: value for key, value in kind.items() if value is not None}
    params.update(cell_size=cell_size, seed=seed, fractal=fractal["mode"])
    # The octave settings only with a fractal: they are refused without one.
    if fractal["mode"] != "none":
        params.update(octaves=fractal["octaves"], lacunarity=fractal["lacunarity"], gain=fractal["gain"])
    return noise, params


def params_from_meta(meta) -> tuple:
    """The noise name and the keyword arguments that made a map, from its sidecar.

    ``noise, params = params_from_meta(meta)``; then ``generate(noise, **params)`` makes the
    same map again, and ``plane(noise, **params, tiles=...)`` evaluates its plane directly.

    >>> m, meta = wangnoise.generate("worley", metric="manhattan", cell_size=8, tile_size=56)
    >>> noise, params = wangnoise.params_from_meta(meta)
    >>> noise, params["metric"], bool((wangnoise.generate(noise, **params)[0] == m).all())
    ('worley', 'manhattan', True)
    """
    spec = _json.loads(_core.check_sidecar(_meta_json(meta)))
    noise, params = _noise_params(spec["noise"], spec["fractal"], spec["cell_size"], spec["seed"])
    params.update(
        colors=meta["colors"],
        tile_size=meta["tile_size"],
        band=meta["band"],
    )
    return noise, params


def set_num_threads(n=None) -> None:
    """Set how many worker threads each call uses; ``None`` (the default) means all cores.

    With ``n = 1`` every call runs on one thread of its own, so calls from several Python
    threads run side by side (the GIL is released while they compute).
    """
    _core.set_num_threads(n)


def get_num_threads() -> int:
    """The number of worker threads each call uses."""
    return _core.get_num_threads()
