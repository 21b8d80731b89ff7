"""Solid noise on Wang cubes from Python (issue 17): volumes, the cube map, 3D points on the
Wang solid, equality with the CLI, refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest

import wangnoise

CUBES = dict(tile_size=16, cell_size=4)


def test_the_cube_map_through_wang_map_addressing_is_the_map():
    m, meta = wangnoise.cube_map("perlin", seed=3, **CUBES)
    assert m.shape == (64, 64, 64) and m.dtype == np.float32
    assert meta["format"] == "wangnoise-cubes" and len(meta["cubes"]) == 64 and "image" not in meta
    # The cube map is a torus: a block of it from any origin is the map rolled.
    v = wangnoise.volume("perlin", addressing="wang-map", cubes=(4, 4, 4), origin=(-1, 2, 5), seed=3, **CUBES)
    assert np.array_equal(v, np.roll(m, (-5 * 16, -2 * 16, 16), axis=(0, 1, 2)))


def test_the_solid_is_assembled_from_the_cube_map():
    """Invariant 1: every cube of a block of the solid is a cube of the map, the one whose faces
    match its neighbours (found here by search, independently of the core's mapping)."""
    m, meta = wangnoise.cube_map("better-gradient", tile_size=24, cell_size=4, seed=1)
    v = wangnoise.volume("better-gradient", cubes=(3, 2, 2), tile_size=24, cell_size=4, seed=1, mapping="md5")
    t = 24
    cubes = {}
    for c in meta["cubes"]:
        col, row, layer = c["at"]
        cubes[m[layer * t : (layer + 1) * t, row * t : (row + 1) * t, col * t : (col + 1) * t].tobytes()] = c["faces"]
    faces = {}
    for z in range(2):
        for y in range(2):
            for x in range(3):
                block = v[z * t : (z + 1) * t, y * t : (y + 1) * t, x * t : (x + 1) * t]
                assert block.tobytes() in cubes, f"cube ({x}, {y}, {z}) is not a cube of the map"
                faces[x, y, z] = cubes[block.tobytes()]
    # Neighbours share their faces: E = next W, S = next N, B = next F.
    for (x, y, z), f in faces.items():
        for axis, nxt in enumerate([(x + 1, y, z), (x, y + 1, z), (x, y, z + 1)]):
            if nxt in faces:
                assert f[2 * axis + 1] == faces[nxt][2 * axis], (x, y, z, axis)


def test_3d_points_on_the_wang_solid_are_the_volume():
    v = wangnoise.volume("worley", cubes=(2, 1, 1), tile_size=20, mapping="perm:8", **{"cell_size": 4})
    zz, yy, xx = np.meshgrid(np.arange(20), np.arange(20), np.arange(40), indexing="ij")
    p = wangnoise.sample("worley", xx + 0.5, yy + 0.5, zz + 0.5, addressing="wang-plane", tile_size=20,
                         cell_size=4, mapping="perm:8")
    assert np.array_equal(p, v)


def test_volumes_and_cube_maps_equal_the_cli(cli, tmp_path):
    out = tmp_path / "v.npy"
    cli.run("volume", "olano", "--tile-size", "16", "--cell-size", "4", "--cubes", "2x1x3", "--origin", "-3,0,9",
            "--mapping", "md5", "-o", out)
    v = wangnoise.volume("olano", cubes=(2, 1, 3), origin=(-3, 0, 9), mapping="md5", **CUBES)
    assert np.array_equal(np.load(out), v)
    out = tmp_path / "cubes.npy"
    cli.run("cube-map", "perlin", "--tile-size", "16", "--cell-size", "4", "--fractal", "fbm", "--octaves", "2",
            "-o", out)
    m, meta = wangnoise.cube_map("perlin", fractal="fbm", octaves=2, **CUBES)
    assert np.array_equal(np.load(out), m)
    side = json.loads(out.with_suffix(".json").read_text())
    assert side.pop("image") == "cubes.npy" and isinstance(side.pop("image_crc32"), int)
    assert side == meta
    # load_cube_map reads the CLI's files, checked against each other.
    m2, meta2 = wangnoise.load_cube_map(out.with_suffix(".json"))
    assert np.array_equal(m2, m) and meta2["image"] == "cubes.npy"
    out.write_bytes(out.read_bytes()[:-4] + b"\0\0\0\0")
    with pytest.raises(ValueError, match="CRC"):
        wangnoise.load_cube_map(out)


@pytest.mark.parametrize(
    "call, exc, needle",
    [
        (lambda: wangnoise.volume("perlin", cubes=(1000, 1000, 1000)), ValueError, "32000x32000x32000 voxels"),
        (lambda: wangnoise.volume("perlin", cubes=(2, 0, 2)), ValueError, "invalid cubes 0"),
        (lambda: wangnoise.volume("perlin", cubes="2x2x2"), TypeError, "three integers"),
        (lambda: wangnoise.volume("perlin", mapping="bbs"), ValueError, "for Wang cubes"),
        (lambda: wangnoise.volume("perlin", addressing="unbounded", mapping="md5"), TypeError, "wang-solid only"),
        (lambda: wangnoise.volume("perlin", addressing="wang-plane"), ValueError, "wang-solid, wang-map"),
        (lambda: wangnoise.volume("gabor"), ValueError, "at least 3"),
        (lambda: wangnoise.volume("worley"), ValueError, "at least 5"),
        (lambda: wangnoise.cube_map("perlin", colors=4, tile_size=64), ValueError, "1024x1024x1024 voxels"),
        (lambda: wangnoise.volume("perlin", tiles=(2, 2)), TypeError, "unexpected keyword argument 'tiles'"),
    ],
)
def test_refusals(call, exc, needle):
    with pytest.raises(exc) as e:
        call()
    assert needle in str(e.value)
