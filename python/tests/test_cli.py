"""The Python package against the CLI: same numbers, same sidecars, same files, same messages.

Needs the CLI binary in WANGNOISE_BIN (./scripts/test.sh builds it and sets it).
"""

from __future__ import annotations

import json
import zlib
import re

import numpy as np
import pytest

import wangnoise
from conftest import flags

SMALL = dict(tile_size=32, cell_size=8)

# (noise, parameters): every noise, every kind of noise parameter, fractals, K = 3, bands.
GENERATE_CASES = [
    ("perlin", dict(seed=7)),
    ("perlin", dict(table="reference", seed=1)),
    ("perlin-xor", dict(fractal="fbm", octaves=3, seed=2)),
    ("olano", dict(colors=3, seed=3)),
    ("olano", dict(modulus=65521, fractal="turbulence", octaves=2, gain=0.6)),
    ("better-gradient", dict(seed=4, band=2, tile_size=48)),
    ("gabor", dict(f0=0.05, omega0=0.3, impulses=32, seed=5)),
    ("gabor-isotropic", dict(magnitude=2.0, seed=6, colors=3)),
    ("worley", dict(metric="manhattan", output="f2-f1", seed=8, tile_size=56)),
    ("worley", dict(points=3, poisson=False, output="cell-id", band=2, tile_size=48)),
]


def case_id(case):
    noise, params = case
    return noise + "".join(f"-{k}={v}" for k, v in params.items())


def need_flags(cli, command, params):
    for flag in flags(params)[::2]:
        if not cli.supports(command, flag):
            pytest.skip(f"this CLI build has no {flag} flag for `{command}`")


@pytest.mark.parametrize("case", GENERATE_CASES, ids=map(case_id, GENERATE_CASES))
def test_generate_equals_cli(cli, tmp_path, case):
    noise, params = case
    params = {**SMALL, **params}
    need_flags(cli, "generate", params)
    out = tmp_path / "map.npy"
    cli.run("generate", noise, *flags(params), "-o", out)
    data, meta = wangnoise.generate(noise, **params)
    assert data.dtype == np.float32
    np.testing.assert_array_equal(data, np.load(out))
    written = json.loads((tmp_path / "map.json").read_text())
    assert written.pop("image") == "map.npy"
    assert written.pop("image_crc32") == zlib.crc32(out.read_bytes())
    assert meta == written


def test_generate_sidecar_equals_cli_for_png_and_measured_range(cli, tmp_path):
    out = tmp_path / "m.png"
    cli.run("generate", "perlin", "--tile-size", 32, "--cell-size", 8, "--range", "measured", "-o", out)
    _, meta = wangnoise.generate("perlin", tile_size=32, cell_size=8, range="measured", format="png16")
    written = json.loads((tmp_path / "m.json").read_text())
    written.pop("image")
    written.pop("image_crc32")
    assert meta == written
    assert meta["value"]["encoding"] == "png16"


def test_defaults_equal_cli(cli, tmp_path):
    """No parameters at all: the CLI's defaults (512x512 Perlin map, 128 px tiles, cell 16)."""
    cli.run("generate", "perlin", "-o", tmp_path / "d.npy")
    data, meta = wangnoise.generate("perlin")
    np.testing.assert_array_equal(data, np.load(tmp_path / "d.npy"))
    written = json.loads((tmp_path / "d.json").read_text())
    written.pop("image")
    written.pop("image_crc32")
    assert meta == written


PLANE_CASES = [
    ("perlin", dict(mapping="md5", origin=(-2, 5), tiles=(3, 2))),
    ("olano", dict(mapping="perm:15", mapping_seed=9, colors=3, tiles=(2, 3))),
    ("gabor", dict(mapping="bbs", origin=(7, -1), tiles=(2, 2), f0=0.08)),
    ("worley", dict(mapping="stochastic:5x3", tiles=(4, 2), metric="chebyshev", tile_size=40)),
    ("better-gradient", dict(mapping="pcg", fractal="fbm", octaves=2, tiles=(2, 2))),
]


@pytest.mark.parametrize("case", PLANE_CASES, ids=map(case_id, PLANE_CASES))
def test_plane_equals_cli(cli, tmp_path, case):
    noise, params = case
    params = {**SMALL, **params}
    need_flags(cli, "plane", params)
    cli.run("plane", noise, *flags(params), "-o", tmp_path / "direct.npy")
    direct = wangnoise.plane(noise, **params)
    np.testing.assert_array_equal(direct, np.load(tmp_path / "direct.npy"))

    # From a map the CLI made, through the same mapping: the same numbers again (invariant 1).
    map_params = {k: v for k, v in params.items() if k not in ("mapping", "mapping_seed", "origin", "tiles")}
    cli.run("generate", noise, *flags(map_params), "-o", tmp_path / "map.npy")
    region = {k: params[k] for k in ("mapping", "mapping_seed", "origin", "tiles") if k in params}
    cli.run("plane", "--from", tmp_path / "map.json", *flags(region), "-o", tmp_path / "from.npy")
    m, meta = wangnoise.load_map(tmp_path / "map.json")
    from_map = wangnoise.plane(m, meta, **region)
    np.testing.assert_array_equal(from_map, np.load(tmp_path / "from.npy"))
    np.testing.assert_array_equal(from_map, direct)


SAMPLE_CASES = [
    ("perlin", dict(table="reference", cell_size=1), 3),
    ("perlin", dict(addressing="periodic:64"), 2),
    ("olano", dict(addressing="periodic:64", fractal="fbm", octaves=3), 3),
    ("perlin-xor", dict(addressing="wang-map", tile_size=64), 2),
    ("olano", dict(addressing="wang-plane", mapping="md5"), 2),
    ("better-gradient", dict(), 3),
    ("gabor-isotropic", dict(addressing="wang-plane", colors=3, tile_size=48), 2),
    ("worley", dict(output="f2", addressing="wang-map", tile_size=40, cell_size=8), 2),
]


@pytest.mark.parametrize("case", SAMPLE_CASES, ids=lambda c: case_id(c[:2]) + f"-{c[2]}d")
def test_sample_equals_cli(cli, case):
    noise, params, dim = case
    need_flags(cli, "sample", params)
    rng = np.random.default_rng(len(noise) * 10 + dim)
    pts = rng.uniform(-300, 300, size=(40, dim))
    pts[0, :2] = [3.14, 42.0]
    stdin = "".join(",".join(repr(float(c)) for c in p) + "\n" for p in pts)
    r = cli.run("sample", noise, *flags(params), stdin=stdin)
    want = np.array([np.float32(line) for line in r.stdout.split()], dtype=np.float32)
    got = wangnoise.sample(noise, pts, **params)
    np.testing.assert_array_equal(got, want)
    # float32 input of the same values: the same numbers.
    pts32 = pts.astype(np.float32)
    stdin32 = "".join(",".join(repr(float(c)) for c in p) + "\n" for p in pts32)
    want32 = np.array([np.float32(x) for x in cli.run("sample", noise, *flags(params), stdin=stdin32).stdout.split()])
    np.testing.assert_array_equal(wangnoise.sample(noise, pts32, **params), want32)


@pytest.mark.parametrize("fmt", ["png16", "png8", "exr", "npy"])
def test_cli_files_load_in_python(cli, tmp_path, fmt):
    ext = "png" if fmt.startswith("png") else fmt
    out = tmp_path / f"cli.{ext}"
    cli.run("generate", "perlin-xor", "--tile-size", 32, "--cell-size", 8, "--format", fmt, "-o", out)
    m, meta = wangnoise.load_map(tmp_path / "cli.json")
    assert meta == json.loads((tmp_path / "cli.json").read_text())
    ref, _ = wangnoise.generate("perlin-xor", tile_size=32, cell_size=8)
    if fmt in ("exr", "npy"):
        np.testing.assert_array_equal(m, ref)
    else:
        levels = 255 if fmt == "png8" else 65535
        step = (meta["value"]["max"] - meta["value"]["min"]) / levels
        assert np.abs(m - ref).max() <= 0.5 * step * 1.0001
    # Given the image instead of the sidecar: the same.
    m2, meta2 = wangnoise.load_map(out)
    np.testing.assert_array_equal(m2, m)
    assert meta2 == meta


@pytest.mark.parametrize("ext", ["png", "exr", "npy"])
def test_python_files_read_by_cli(cli, tmp_path, ext):
    m, meta = wangnoise.generate("gabor", tile_size=32, cell_size=8, seed=3)
    side = wangnoise.save_map(tmp_path / f"py.{ext}", m, meta)
    assert side == tmp_path / "py.json"
    cli.run("plane", "--from", side, "--tiles", "3x2", "--origin", "-1,4", "--mapping", "md5", "-o", tmp_path / "p.npy")
    loaded, loaded_meta = wangnoise.load_map(side)
    want = wangnoise.plane(loaded, loaded_meta, tiles=(3, 2), origin=(-1, 4), mapping="md5")
    np.testing.assert_array_equal(np.load(tmp_path / "p.npy"), want)
    # What the CLI would have written, but for the file name.
    cli.run("generate", "gabor", "--tile-size", 32, "--cell-size", 8, "--seed", 3, "-o", tmp_path / f"c.{ext}")
    cli_meta = json.loads((tmp_path / "c.json").read_text())
    assert loaded_meta["image"] == f"py.{ext}"
    file_facts = {"image": None, "image_crc32": None}
    assert {**loaded_meta, **file_facts} == {**cli_meta, **file_facts}


def flag_to_keyword(message: str) -> str:
    """The CLI names flags (`(--cell-size)`, `--f0 is a parameter of`); Python keywords."""
    message = re.sub(r"\(--([a-z0-9-]+)\)", lambda m: f"({m.group(1).replace('-', '_')}=...)", message)
    return re.sub(r"--([a-z0-9][a-z0-9-]*)", lambda m: m.group(1).replace("-", "_"), message)


ERROR_CASES = [
    ("generate", "perlin", dict(cell_size=12)),
    ("generate", "perlin", dict(cell_size=0)),
    ("generate", "perlin", dict(colors=1)),
    ("generate", "perlin", dict(fractal="fbm", octaves=6)),
    ("generate", "perlin", dict(fractal="fbm", octaves=2, lacunarity=1)),
    ("generate", "perlin", dict(gain=0)),
    ("generate", "olano", dict(modulus=1)),
    ("generate", "gabor", dict(f0=-1)),
    ("generate", "gabor", dict(impulses=0)),
    ("generate", "worley", dict(points=0)),
    ("generate", "perlin", dict(band=9, tile_size=32, cell_size=8)),
    ("generate", "perlin", dict(f0=0.1)),
    ("generate", "perlin", dict(tile_size=4096, colors=16, max_memory_mib=1)),
    ("plane", "perlin", dict(mapping="perm:33")),
    ("plane", "perlin", dict(mapping="bbs:3:201", colors=3)),
    ("plane", "perlin", dict(mapping="stochastic:0x3")),
    ("plane", "perlin", dict(mapping="foo:1")),
    ("sample", "gabor", dict(addressing="periodic:8")),
]


@pytest.mark.parametrize("case", ERROR_CASES, ids=lambda c: c[0] + "-" + case_id(c[1:]))
def test_errors_say_what_the_cli_says(cli, case):
    command, noise, params = case
    need_flags(cli, command, params)
    args = [command, noise, *flags(params)]
    func = getattr(wangnoise, command)
    pos = ([[1.5, 2.5]],) if command == "sample" else ()
    if command == "sample":
        args.append("1.5,2.5")
    with pytest.raises((ValueError, TypeError)) as e:
        func(noise, *pos, **params)
    cli_message = flag_to_keyword(cli.error(*args).replace("--max-memory-mib", "max_memory_mib=..."))
    assert str(e.value) == cli_message
