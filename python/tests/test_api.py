"""The Python API on its own: invariants 1 and 2, numpy conventions, files, errors, threads."""

from __future__ import annotations

import concurrent.futures
import doctest
import json
import zlib
import threading
import time

import numpy as np
import pytest

import wangnoise
from conftest import seam_stats, seamless

SMALL = dict(tile_size=32, cell_size=8)


def small(noise):
    """SMALL, with cells small enough for the noise's reach: Worley at 2 points per cell reaches
    2 cells, so a tile must hold 5 (docs/noises.md)."""
    return dict(SMALL, cell_size=4) if noise == "worley" else SMALL
MAPPINGS = {2: ["pcg", "md5", "perm:16", "bbs", "stochastic:7x5"], 3: ["pcg", "md5", "perm:15", "bbs:3:209"]}


def test_docstring_examples():
    r = doctest.testmod(wangnoise, extraglobs={"wangnoise": wangnoise}, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert r.attempted > 20
    assert r.failed == 0


def test_three_lines():
    tiles, meta = wangnoise.generate("perlin", fractal="fbm", octaves=4, cell_size=32)
    texture = wangnoise.plane(tiles, meta, tiles=(8, 4))
    assert texture.shape == (512, 1024) and texture.dtype == np.float32
    # Non-repeating: no two 128-px tile blocks of the first row are equal unless their tiles are.
    edges = wangnoise.tile_edges(meta, tiles=(8, 4))
    blocks = [texture[:128, 128 * i : 128 * (i + 1)] for i in range(8)]
    for i in range(8):
        for j in range(i + 1, 8):
            same_tile = (edges[0, i] == edges[0, j]).all()
            assert (blocks[i] == blocks[j]).all() == same_tile


# ---------------------------------------------------------------------------------------------
# Invariant 1: map equals plane


@pytest.mark.parametrize("noise", wangnoise.NOISES)
@pytest.mark.parametrize("colors", [2, 3])
def test_invariant_1_map_equals_plane(noise, colors):
    for i, mapping in enumerate(MAPPINGS[colors]):
        # The least band, and a wider one (strips of identical pixels along the edges).
        band = None if i % 2 == 0 else 2
        params = dict(small(noise), colors=colors, seed=11 * i + colors, band=band)
        if band:
            params["tile_size"] = 48
        if noise in ("perlin", "olano") and i == 1:
            params.update(fractal="fbm", octaves=2)
        m, meta = wangnoise.generate(noise, **params)
        region = dict(tiles=(5, 4), origin=(-3, -2), mapping=mapping, mapping_seed=i)
        assembled = wangnoise.plane(m, meta, **region)
        direct = wangnoise.plane(noise, **params, **region)
        np.testing.assert_array_equal(assembled, direct, err_msg=f"{noise} K={colors} {mapping}")


@pytest.mark.parametrize("noise", wangnoise.NOISES)
@pytest.mark.parametrize("colors", [2, 3])
def test_corner_tiles_map_equals_plane(noise, colors):
    """Corner tiles (tiles_kind="corner"): the sidecar lists every corner tile with its corner
    colors, and the plane read from the map equals the directly evaluated corner plane and its
    points; the edge-tile plane of the same noise is another surface."""
    params = dict(small(noise), colors=colors, seed=3 + colors, tiles_kind="corner")
    m, meta = wangnoise.generate(noise, **params)
    assert meta["tile_kind"] == "corner" and meta["layout"] == "corner-torus"
    corners = {(t["nw"], t["ne"], t["sw"], t["se"]) for t in meta["tiles"]}
    assert len(corners) == colors**4 == len(meta["tiles"])
    region = dict(tiles=(4, 3), origin=(-2, 5), mapping="md5")
    assembled = wangnoise.plane(m, meta, **region)
    direct = wangnoise.plane(noise, **params, **region)
    np.testing.assert_array_equal(assembled, direct, err_msg=f"{noise} K={colors}")
    edge = wangnoise.plane(noise, **dict(params, tiles_kind="edge"), **region)
    assert not np.array_equal(edge, direct)
    # tile_edges(meta) gives the corner-pair edges of the tiles the plane reads: each one an
    # entry of the sidecar, and neighbours agree.
    e = wangnoise.tile_edges(meta, tiles=(4, 3), origin=(-2, 5), mapping="md5")
    listed = {(t["w"], t["e"], t["n"], t["s"]) for t in meta["tiles"]}
    assert all(tuple(int(v) for v in e[y, x]) in listed for y in range(3) for x in range(4))
    assert (e[:, :-1, 1] == e[:, 1:, 0]).all() and (e[:-1, :, 3] == e[1:, :, 2]).all()
    assert e.max() >= colors  # corner pairs, not edge colors
    h, w = direct.shape
    xs = -2 * 32 + np.arange(w) + 0.5
    ys = 5 * 32 + np.arange(h)[:, None] + 0.5
    pts = wangnoise.sample(noise, xs, ys, addressing="wang-plane", mapping="md5", **params)
    np.testing.assert_allclose(pts, direct, rtol=0, atol=2e-6)


@pytest.mark.parametrize("noise", wangnoise.NOISES)
def test_invariant_1_through_points(noise):
    """Points at pixel centres, Wang-plane addressing, equal the plane read from the map."""
    m, meta = wangnoise.generate(noise, **small(noise), seed=5)
    tiles, origin = (3, 2), (-7, 4)
    assembled = wangnoise.plane(m, meta, tiles=tiles, origin=origin, mapping="md5")
    h, w = assembled.shape
    xs = origin[0] * 32 + np.arange(w) + 0.5
    ys = origin[1] * 32 + np.arange(h)[:, None] + 0.5
    pts = wangnoise.sample(noise, xs, ys, addressing="wang-plane", mapping="md5", **small(noise), seed=5)
    assert pts.shape == (h, w)
    np.testing.assert_allclose(pts, assembled, rtol=0, atol=2e-6)
    # And the map itself through wang-map addressing.
    side = m.shape[0]
    grid = np.stack(np.meshgrid(np.arange(side) + 0.5, np.arange(side) + 0.5), axis=-1)
    np.testing.assert_allclose(
        wangnoise.sample(noise, grid, addressing="wang-map", **small(noise), seed=5), m, rtol=0, atol=2e-6
    )
    np.testing.assert_array_equal(wangnoise.render(noise, side, addressing="wang-map", **small(noise), seed=5), m)


# ---------------------------------------------------------------------------------------------
# Invariant 2: seamless


@pytest.mark.parametrize("noise", wangnoise.NOISES)
def test_invariant_2_seamless_and_a_broken_map_is_caught(noise):
    params = dict(tile_size=32, cell_size=4, seed=11)
    for colors in (2, 3):
        m, meta = wangnoise.generate(noise, **params, colors=colors)
        for mapping in MAPPINGS[colors]:
            plane = wangnoise.plane(m, meta, tiles=(12, 10), origin=(-2, 1), mapping=mapping, mapping_seed=5)
            st = seam_stats(plane, 32)
            assert seamless(st), (noise, colors, mapping, st)
        # Mutation: the same noise as an ordinary texture of map size, read as if it were a map.
        broken = wangnoise.render(noise, m.shape[0], cell_size=4, seed=11)
        st = seam_stats(wangnoise.plane(broken, meta, tiles=(12, 10), mapping="pcg"), 32)
        assert not seamless(st), (noise, colors, st)


# ---------------------------------------------------------------------------------------------
# Points: shapes, broadcasting, dtypes


def test_points_shapes_and_broadcasting():
    rng = np.random.default_rng(1)
    p = rng.uniform(-100, 100, size=(4, 5, 2))
    v = wangnoise.sample("perlin", p)
    assert v.shape == (4, 5) and v.dtype == np.float32
    np.testing.assert_array_equal(v, wangnoise.sample("perlin", p[..., 0], p[..., 1]))
    np.testing.assert_array_equal(v.ravel(), wangnoise.sample("perlin", p.reshape(-1, 2)))
    # Broadcasting: a column of y against a row of x.
    x, y = np.arange(7.0) * 3.1, np.arange(3.0)[:, None] * 2.7
    g = wangnoise.sample("olano", x, y)
    assert g.shape == (3, 7)
    np.testing.assert_array_equal(g, wangnoise.sample("olano", *np.broadcast_arrays(x, y)))
    assert wangnoise.sample("olano", x, 5.0).shape == (7,)
    # 3D, separate and stacked.
    p3 = rng.uniform(-50, 50, size=(6, 3))
    np.testing.assert_array_equal(
        wangnoise.sample("perlin-xor", p3), wangnoise.sample("perlin-xor", p3[:, 0], p3[:, 1], p3[:, 2])
    )
    assert wangnoise.sample("better-gradient", p3[:, 0], p3[:, 1], 2.5).shape == (6,)
    # Scalars give a numpy scalar; empty arrays an empty result.
    s = wangnoise.sample("perlin", 1.5, 2.5)
    assert isinstance(s, np.float32) and s == wangnoise.sample("perlin", [1.5, 2.5])
    assert wangnoise.sample("perlin", np.zeros((0, 2))).shape == (0,)
    assert wangnoise.sample("perlin", np.zeros((2, 0, 3))).shape == (2, 0)


def test_points_dtypes_and_layouts():
    rng = np.random.default_rng(2)
    p64 = rng.uniform(-100, 100, size=(50, 2))
    p32 = p64.astype(np.float32)
    v32 = wangnoise.sample("gabor", p32)
    np.testing.assert_array_equal(v32, wangnoise.sample("gabor", p32.astype(np.float64)))
    ints = np.arange(20).reshape(10, 2)
    np.testing.assert_array_equal(wangnoise.sample("worley", ints), wangnoise.sample("worley", ints.astype(float)))
    np.testing.assert_array_equal(wangnoise.sample("worley", ints.tolist()), wangnoise.sample("worley", ints))
    # Non-contiguous and Fortran-ordered views.
    big = rng.uniform(-10, 10, size=(8, 6, 2))
    view = big[::2, ::3]
    np.testing.assert_array_equal(wangnoise.sample("perlin", view), wangnoise.sample("perlin", view.copy()))
    f = np.asfortranarray(big)
    np.testing.assert_array_equal(wangnoise.sample("perlin", f), wangnoise.sample("perlin", big))
    want = wangnoise.sample("perlin", big)
    np.testing.assert_array_equal(wangnoise.sample("perlin", big[::-1, ::-1])[::-1, ::-1], want)
    np.testing.assert_array_equal(wangnoise.sample("perlin", big.astype(">f8")), want)
    unaligned = np.frombuffer(b"\0" + big.tobytes(), dtype=np.float64, offset=1).reshape(big.shape)
    assert not unaligned.flags.aligned
    np.testing.assert_array_equal(wangnoise.sample("perlin", unaligned), want)
    half = big.astype(np.float16)
    np.testing.assert_array_equal(wangnoise.sample("perlin", half), wangnoise.sample("perlin", half.astype(float)))
    ro = big.copy()
    ro.flags.writeable = False
    np.testing.assert_array_equal(wangnoise.sample("perlin", ro), want)
    bad = big.copy()
    bad[3, 4, 1] = np.nan
    with pytest.raises(ValueError, match=r"invalid point \(.*, nan\) at index \(3, 4\)"):
        wangnoise.sample("perlin", bad)
    with pytest.raises(ValueError, match=r"invalid point \(0.0, inf\) at index \(0, 1\)"):
        wangnoise.sample("perlin", np.arange(3.0)[:, None], np.array([0.0, np.inf]))


def test_sample_equals_render_at_pixel_centres():
    for noise in wangnoise.NOISES:
        img = wangnoise.render(noise, (40, 24), origin=(-13, 5), fractal="turbulence", octaves=2, cell_size=8)
        xs, ys = np.meshgrid(np.arange(-13, 27) + 0.5, np.arange(5, 29) + 0.5)
        v = wangnoise.sample(noise, xs, ys, fractal="turbulence", octaves=2, cell_size=8)
        np.testing.assert_allclose(v, img, rtol=0, atol=2e-6, err_msg=noise)


def test_periodic_repeats():
    p = wangnoise.render("better-gradient", (192, 64), addressing="periodic:64", cell_size=16)
    np.testing.assert_array_equal(p[:, :64], p[:, 64:128])
    np.testing.assert_array_equal(p[:, :64], p[:, 128:])
    a = wangnoise.sample("perlin", [[1.25, 2.5, 3.75]], addressing="periodic:32")
    b = wangnoise.sample("perlin", [[1.25 + 64, 2.5 - 32, 3.75 + 96]], addressing="periodic:32")
    np.testing.assert_array_equal(a, b)


# ---------------------------------------------------------------------------------------------
# Maps, sidecars and files


def test_sidecar_dict():
    # Worley at 2 points per cell reaches 2 cells: a tile of 5 cells at least.
    m, meta = wangnoise.generate("worley", colors=3, seed=9, tile_size=40, cell_size=8)
    assert m.shape == (360, 360)
    assert meta["format"] == "wangnoise-map" and meta["version"] == 2 and meta["layout"] == "wei2004"
    assert (meta["seed"], meta["colors"], meta["tile_size"], meta["cell_size"]) == (9, 3, 40, 8)
    assert meta["band"] == 2 and meta["channels"] == 1 and "image" not in meta
    assert meta["noise"] == {
        "kind": "worley",
        **wangnoise.noise_defaults("worley"),
        "fractal": {"mode": "none", "octaves": 1, "lacunarity": 2, "gain": 0.5},
    }
    assert len(meta["tiles"]) == 81
    assert meta["value"] == {"encoding": "npy-f32", "min": 0.0, "max": meta["value"]["max"]}
    json.dumps(meta)  # plain JSON types only
    # Wei's layout: every tile at its place, and the map's content keyed by it.
    t = {(e["w"], e["e"], e["n"], e["s"]): (e["col"], e["row"]) for e in meta["tiles"]}
    assert len(t) == 81
    edges = wangnoise.tile_edges(meta, tiles=(4, 3), origin=(5, -2), mapping="md5")
    plane = wangnoise.plane(m, meta, tiles=(4, 3), origin=(5, -2), mapping="md5")
    for ty in range(3):
        for tx in range(4):
            col, row = t[tuple(int(c) for c in edges[ty, tx])]
            np.testing.assert_array_equal(
                plane[40 * ty : 40 * ty + 40, 40 * tx : 40 * tx + 40], m[40 * row : 40 * row + 40, 40 * col : 40 * col + 40]
            )


def test_measured_range_and_formats():
    m, meta = wangnoise.generate("perlin", range="measured", format="png8", **SMALL)
    assert meta["value"] == {"encoding": "png8", "min": float(m.min()), "max": float(m.max())}
    _, meta = wangnoise.generate("perlin", format="exr", **SMALL)
    assert meta["value"] == {"encoding": "exr-f32", "min": -1.0, "max": 1.0}


@pytest.mark.parametrize("name,fmt,exact", [("a.npy", None, True), ("a.exr", None, True),
                                            ("a.png", None, False), ("a.png", "png8", False)])
def test_save_load_round_trip(tmp_path, name, fmt, exact):
    m, meta = wangnoise.generate("gabor-isotropic", **SMALL)
    side = wangnoise.save_map(tmp_path / name, m, meta, format=fmt)
    assert side == tmp_path / "a.json"
    m2, meta2 = wangnoise.load_map(side)
    assert m2.dtype == np.float32 and m2.shape == m.shape
    enc = {"npy": "npy-f32", "exr": "exr-f32"}.get(name[2:], fmt or "png16")
    assert meta2["image_crc32"] == zlib.crc32((tmp_path / name).read_bytes())
    assert meta2 == {**meta, "image": name, "image_crc32": meta2["image_crc32"], "value": {**meta["value"], "encoding": enc}}
    assert json.loads(side.read_text()) == meta2
    if exact:
        np.testing.assert_array_equal(m2, m)
    else:
        lo, hi = meta["value"]["min"], meta["value"]["max"]
        step = (hi - lo) / (255 if fmt == "png8" else 65535)
        inside = np.clip(m, lo, hi)
        assert np.abs(m2 - inside).max() <= 0.5 * step * 1.0001
    # Saved again from what was loaded: the same files' content.
    wangnoise.save_map(tmp_path / ("b" + name[1:]), m2, meta2, format=fmt)
    m3, meta3 = wangnoise.load_map(tmp_path / ("b" + name[1:]))
    np.testing.assert_array_equal(m3, m2)
    file_facts = {"image": None, "image_crc32": None}
    assert {**meta3, **file_facts} == {**meta2, **file_facts}


def test_rgb_maps(tmp_path):
    m, meta = wangnoise.generate("perlin", **SMALL)
    rgb = np.stack([m, -m, np.abs(m)], axis=-1)
    side = wangnoise.save_map(tmp_path / "rgb.exr", rgb, meta)
    back, meta2 = wangnoise.load_map(side)
    assert back.shape == (128, 128, 3) and meta2["channels"] == 3
    np.testing.assert_array_equal(back, rgb)
    p = wangnoise.plane(back, meta2, tiles=(3, 2), mapping="md5")
    assert p.shape == (64, 96, 3)
    np.testing.assert_array_equal(p[..., 0], wangnoise.plane(m, meta, tiles=(3, 2), mapping="md5"))


def test_params_from_meta_regenerates():
    for noise in wangnoise.NOISES:
        m, meta = wangnoise.generate(noise, seed=4, fractal="fbm", octaves=2, band=2, tile_size=48, cell_size=8)
        name, params = wangnoise.params_from_meta(meta)
        assert name == noise
        m2, meta2 = wangnoise.generate(name, **params)
        np.testing.assert_array_equal(m2, m)
        assert meta2 == meta


def test_both_render_paths_agree():
    for noise in wangnoise.NOISES:
        a, _ = wangnoise.generate(noise, path="optimized", **small(noise))
        b, _ = wangnoise.generate(noise, path="default", **small(noise))
        np.testing.assert_array_equal(a, b, err_msg=noise)


# ---------------------------------------------------------------------------------------------
# Bad input


BAD = [
    (lambda: wangnoise.generate("simplex"), ValueError, "invalid noise 'simplex': accepted: perlin"),
    (lambda: wangnoise.generate("perlin", cell_size=12), ValueError, "not a multiple of the cell size 12"),
    (lambda: wangnoise.generate("perlin", cell_size=-1), ValueError, "invalid cell size -1 (cell_size=...)"),
    (lambda: wangnoise.generate("perlin", cell_size=2**40), ValueError, "invalid cell size 1099511627776 (cell_size=...)"),
    (lambda: wangnoise.generate("perlin", cell_size=16.0), TypeError, "cell_size must be an integer, not float"),
    (lambda: wangnoise.generate("perlin", seed=True), TypeError, "seed must be an integer, not bool"),
    (lambda: wangnoise.generate("perlin", fractal="fmb"), ValueError, "invalid fractal 'fmb'"),
    (lambda: wangnoise.generate("perlin", f0=0.1), TypeError, "f0 is a parameter of gabor, gabor-isotropic, not of perlin"),
    (lambda: wangnoise.generate("perlin-xor", table="seeded"), TypeError, "parameters of perlin-xor: gradients"),
    (lambda: wangnoise.generate("perlin", color=3), TypeError, "generate() got an unexpected keyword argument 'color'"),
    (lambda: wangnoise.generate("perlin", table="ref"), ValueError, "invalid perlin table 'ref': accepted: one of seeded, reference"),
    (lambda: wangnoise.generate("gabor", f0=-1), ValueError, "invalid gabor frequency f0 -1 (f0=...)"),
    (lambda: wangnoise.generate("gabor", omega0=float("inf")), ValueError, "invalid omega0 inf: accepted: a finite number"),
    (lambda: wangnoise.generate("gabor", a="x"), TypeError, "a must be a number, not str"),
    (lambda: wangnoise.generate("worley", metric="cosine"), ValueError, "invalid worley metric 'cosine'"),
    (lambda: wangnoise.generate("worley", poisson="no"), TypeError, "poisson must be a bool, not str"),
    (lambda: wangnoise.generate("olano", modulus=70000), ValueError, "invalid olano modulus 70000 (modulus=...)"),
    (lambda: wangnoise.generate("perlin", colors=17), ValueError, "invalid color count 17"),
    (lambda: wangnoise.generate("perlin", tiles_kind="corners"), ValueError, "invalid tile kind 'corners': accepted: edge, corner"),
    (lambda: wangnoise.generate("perlin", tiles_kind="corner", colors=4), ValueError, "invalid corner color count 4"),
    (lambda: wangnoise.render("perlin", (8, 8), tiles_kind="corner"), TypeError, "tiles_kind applies to addressing wang-map"),
    (lambda: wangnoise.generate("perlin", format="tif"), ValueError, 'invalid image format "tif"'),
    (lambda: wangnoise.generate("perlin", range="auto"), ValueError, "invalid range 'auto'"),
    (lambda: wangnoise.generate("perlin", path="fast"), ValueError, "invalid path 'fast'"),
    (lambda: wangnoise.generate("perlin", colors=16, max_memory_mib=10), ValueError, "raise it with max_memory_mib="),
    (lambda: wangnoise.plane("perlin", mapping="perm:7"), ValueError, "invalid permutation table size 7"),
    (lambda: wangnoise.plane("perlin", tiles=(0, 1)), ValueError, "invalid tiles (0, 1)"),
    (lambda: wangnoise.plane("perlin", tiles=(1, 2, 3)), ValueError, "expected a pair of integers"),
    (lambda: wangnoise.plane("perlin", tiles="3x2"), TypeError, "tiles must be a pair of integers"),
    (lambda: wangnoise.plane("perlin", {}), TypeError, "takes no meta"),
    (lambda: wangnoise.plane(np.zeros((128, 128))), TypeError, "needs the map's sidecar dict"),
    (lambda: wangnoise.plane(np.zeros((128, 128)), {"format": "x", "version": 1}), ValueError, "sidecar field `format`"),
    (lambda: wangnoise.plane(np.zeros((2, 2)), "meta"), TypeError, "meta must be a dict"),
    (lambda: wangnoise.sample("perlin", [1.0, 2.0, 3.0, 4.0]), ValueError, "expected an array of shape (..., 2)"),
    (lambda: wangnoise.sample("perlin"), TypeError, "got 0 coordinate arguments"),
    (lambda: wangnoise.sample("perlin", [1, 2], [1, 2, 3]), ValueError, "do not broadcast together"),
    (lambda: wangnoise.sample("perlin", [[1, 2], [np.inf, 0]]), ValueError, "invalid point (inf, 0.0) at index (1,)"),
    (lambda: wangnoise.sample("perlin", [[1 + 2j, 2]]), TypeError, "not dtype complex128"),
    (lambda: wangnoise.sample("perlin", [[True, False]]), TypeError, "not dtype bool"),
    (lambda: wangnoise.sample("gabor", [[1, 2, 3]], addressing="periodic:8"), ValueError,
     "multiple of every octave's cell size"),
    (lambda: wangnoise.sample("perlin", [[1, 2, 3]], addressing="wang-plane", mapping="stochastic"), ValueError,
     "for Wang cubes"),
    (lambda: wangnoise.sample("perlin", [[1, 2]], addressing="periodic:0"), ValueError, "invalid period 0"),
    (lambda: wangnoise.sample("perlin", [[1, 2]], addressing="toroidal"), ValueError, "invalid addressing 'toroidal'"),
    (lambda: wangnoise.sample("perlin", [[1, 2]], mapping="md5"), TypeError, "mapping applies to addressing wang-plane only"),
    (lambda: wangnoise.render("perlin", (8, 8), tile_size=64), TypeError, "tile_size applies to addressing wang-map"),
    (lambda: wangnoise.render("perlin", (8, -8)), ValueError, "invalid size -8"),
    (lambda: wangnoise.load_map("/nonexistent/map.json"), FileNotFoundError, "/nonexistent/map.json"),
    (lambda: wangnoise.set_num_threads(0), ValueError, "invalid thread count 0"),
    (lambda: wangnoise.noise_defaults("value"), ValueError, "invalid noise 'value'"),
]


@pytest.mark.parametrize("call,exc,message", BAD, ids=[b[2][:40] for b in BAD])
def test_bad_input(call, exc, message):
    with pytest.raises(exc) as e:
        call()
    assert message in str(e.value)


def test_load_map_memory_limit_names_the_keyword(tmp_path):
    m, meta = wangnoise.generate("perlin", **SMALL)
    side = wangnoise.save_map(tmp_path / "m.npy", m, meta)
    with pytest.raises(ValueError) as e:
        wangnoise.load_map(side, max_memory_mib=0)
    assert "needs about" in str(e.value) and "max_memory_mib=" in str(e.value)
    assert "--max-memory-mib" not in str(e.value)  # the CLI's spelling, not Python's
    np.testing.assert_array_equal(wangnoise.load_map(side, max_memory_mib=1)[0], m)


def test_bad_files(tmp_path):
    m, meta = wangnoise.generate("perlin", **SMALL)
    with pytest.raises(ValueError, match="does not end in .exr as format exr writes"):
        wangnoise.save_map(tmp_path / "a.png", m, meta, format="exr")
    with pytest.raises(ValueError, match="accepted extensions"):
        wangnoise.save_map(tmp_path / "a.tif", m, meta)
    with pytest.raises(ValueError, match="image size"):
        wangnoise.save_map(tmp_path / "a.npy", m[:64], meta)
    with pytest.raises(ValueError, match="invalid map of shape \\(128, 128, 2\\)"):
        wangnoise.save_map(tmp_path / "a.npy", np.zeros((128, 128, 2)), meta)
    wangnoise.save_map(tmp_path / "ok.npy", m, meta)
    (tmp_path / "ok.npy").write_bytes(b"not a map")
    with pytest.raises(ValueError, match="ok.npy"):
        wangnoise.load_map(tmp_path / "ok.json")
    (tmp_path / "ok.json").write_text("{")
    with pytest.raises(ValueError, match="not JSON"):
        wangnoise.load_map(tmp_path / "ok.json")
    with pytest.raises(ValueError, match="does not match its sidecar"):
        wangnoise.plane(m[:, :64], meta)
    with pytest.raises(TypeError, match="cannot be used with a map"):
        wangnoise.plane(m, meta, seed=3)
    with pytest.raises(TypeError, match="not JSON"):
        wangnoise.save_map(tmp_path / "x.npy", m, {**meta, "extra": object()})


# ---------------------------------------------------------------------------------------------
# Threads


def test_deterministic_on_any_thread_count():
    pts = np.random.default_rng(3).uniform(-1e4, 1e4, size=(20000, 2))
    want_map, _ = wangnoise.generate("gabor", **SMALL)
    want_pts = wangnoise.sample("worley", pts)
    for n in (1, 2, 3):
        wangnoise.set_num_threads(n)
        assert wangnoise.get_num_threads() == n
        np.testing.assert_array_equal(wangnoise.generate("gabor", **SMALL)[0], want_map)
        np.testing.assert_array_equal(wangnoise.sample("worley", pts), want_pts)
    wangnoise.set_num_threads(None)
    assert wangnoise.get_num_threads() >= 1


@pytest.mark.parametrize("threads", [None, 1])
def test_concurrent_calls_from_python_threads(threads):
    wangnoise.set_num_threads(threads)
    seeds = list(range(8))
    serial = [wangnoise.plane("perlin", seed=s, tiles=(2, 2), **SMALL) for s in seeds]
    with concurrent.futures.ThreadPoolExecutor(4) as pool:
        parallel = list(pool.map(lambda s: wangnoise.plane("perlin", seed=s, tiles=(2, 2), **SMALL), seeds))
    for a, b in zip(serial, parallel):
        np.testing.assert_array_equal(a, b)


def test_the_gil_is_released_while_computing():
    """Another Python thread runs while a call computes. Not a timing test: with the GIL held
    through the call, no tick of the other thread could fall in the middle of the call."""
    wangnoise.set_num_threads(1)
    started, done = threading.Event(), threading.Event()
    ticks = []

    def counter():
        started.set()
        while not done.is_set():
            ticks.append(time.perf_counter())

    t = threading.Thread(target=counter)
    t.start()
    started.wait()
    t0 = time.perf_counter()
    wangnoise.render("gabor", (384, 384), cell_size=16)  # tens to hundreds of milliseconds
    t1 = time.perf_counter()
    done.set()
    t.join()
    lo, hi = t0 + 0.25 * (t1 - t0), t0 + 0.75 * (t1 - t0)
    assert any(lo < tick < hi for tick in ticks), f"no other Python thread ran during a {t1 - t0:.3f} s call"


@pytest.mark.parametrize("noise", ["perlin", "worley"])
def test_tile_variants_map_equals_plane(noise):
    """Tile variants (variants=2): the map holds two copies of the tile set side by side, the
    sidecar lists both, and the plane read from the map equals the directly evaluated plane."""
    params = dict(small(noise), colors=2, seed=5, variants=2)
    m, meta = wangnoise.generate(noise, **params)
    assert meta["variants"] == 2 and m.shape == (meta["height"], 2 * meta["height"]) == (meta["height"], meta["width"])
    assert len(meta["tiles"]) == 32 and {t.get("variant", 0) for t in meta["tiles"]} == {0, 1}
    region = dict(tiles=(4, 3), origin=(-2, 5), mapping="md5")
    assembled = wangnoise.plane(m, meta, **region)
    direct = wangnoise.plane(noise, **params, **region)
    np.testing.assert_array_equal(assembled, direct, err_msg=noise)
    assert not np.array_equal(direct, wangnoise.plane(noise, **dict(params, variants=1), **region))
    with pytest.raises(ValueError, match="tile variant count 0: accepted: 1 to 64"):
        wangnoise.generate(noise, **dict(params, variants=0))
