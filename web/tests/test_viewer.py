"""The viewer in headless Chromium: the maps its wasm module makes equal the native core's bit
for bit; the Wang panel (the shader export's sampler over that map) equals the CPU plane exactly
for nearest sampling, on WebGL2 and WebGPU; the periodic panel is the same noise repeated
plainly; its shaders are `wangnoise shader`'s; a changed parameter changes the picture."""

import numpy as np
import pytest

from viewer_support import BACKENDS, box_reduce, chain_levels, cli, native_map, sidecar

try:
    import wangnoise
except ImportError:  # the periodic reference needs the Python package (scripts/test.sh installs it)
    wangnoise = None

# One config a noise, small maps (the wasm module runs on one thread).
CONFIGS = [
    dict(noise="perlin", cell_size=16, seed=5, colors=2, tile_size=64, fractal="fbm", octaves=3),
    dict(noise="perlin-xor", cell_size=8, seed=1, colors=3, tile_size=32),
    dict(noise="olano", cell_size=16, seed=2, colors=2, tile_size=32, gradients="cube"),
    dict(noise="gabor", cell_size=16, seed=3, colors=2, tile_size=32, f0=0.1),
    dict(noise="gabor-isotropic", cell_size=16, seed=4, colors=2, tile_size=32),
    dict(noise="worley", cell_size=8, seed=6, colors=2, tile_size=64, metric="manhattan", output="f2-f1"),
    dict(noise="better-gradient", cell_size=8, seed=7, colors=2, tile_size=32, fractal="turbulence", octaves=2),
]


# Every noise, Gabor included, uses only arithmetic the native and wasm32 builds share (Gabor's
# exp and cos are the core's own f32 polynomials, not libm's), so maps agree bit for bit.
def assert_same(got, want, what):
    want = np.asarray(want, dtype=np.float32)
    assert got.shape == want.shape, what
    assert got.tobytes() == want.tobytes(), f"{what}: {np.count_nonzero(got != want)} samples differ"


def test_wasm_maps_equal_the_native_core_bit_for_bit(open_viewer, tmp_path):
    if wangnoise is None:
        pytest.fail("the periodic reference needs the wangnoise Python package (pip install ./python)")
    v = open_viewer("webgl2")
    for config in CONFIGS:
        noise = config["noise"]
        info = v.configure(**config)
        _, wang, periodic = v.maps(v.request())
        native, _ = native_map(tmp_path, config, noise)
        side, levels = info["side"], info["levels"]
        got = chain_levels(wang, side, levels)
        assert_same(got[0], native, f"{noise} map")
        # The chain is the core's box reduction (what `generate --mips` writes), bit for bit.
        for l in range(1, levels):
            assert got[l].tobytes() == box_reduce(got[l - 1]).tobytes(), (noise, l)
        params = {k: val for k, val in config.items() if k not in ("noise", "colors", "tile_size")}
        ref = wangnoise.render(noise, (side, side), addressing=f"periodic:{side}", **params)
        assert_same(chain_levels(periodic, side, levels)[0], ref, f"{noise} periodic texture")


# Regions of the plane: (config, mapping, origin tile, tiles).
PLANES = [
    (dict(noise="perlin", cell_size=16, seed=5, colors=2, tile_size=64, fractal="fbm", octaves=3), "pcg", (-3, 2), (4, 2)),
    (dict(noise="worley", cell_size=8, seed=6, colors=3, tile_size=64), "md5", (1000, -7), (4, 3)),
    # A mapping that reads its permutation tables from the bound table texture.
    (dict(noise="perlin-xor", cell_size=16, seed=2, colors=2, tile_size=32), "perm:8", (5, -9), (4, 3)),
]


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("plane", PLANES, ids=["perlin-pcg", "worley-md5", "xor-perm8"])
def test_nearest_view_equals_the_cpu_plane(open_viewer, tmp_path, backend, plane):
    config, mapping, (tx, ty), (w, h) = plane
    v = open_viewer(backend)
    v.configure(**config, mapping=mapping)
    _, json_path = native_map(tmp_path, config)
    s = config["tile_size"]
    for level in (0, 1):
        out = tmp_path / f"plane{level}.npy"
        cli("plane", "--from", json_path, "--mapping", mapping, "--tiles", f"{w}x{h}", "--origin", f"{tx},{ty}",
            "--level", level, "-o", out)
        want = np.load(out).astype(np.float32)
        scale = 2**level
        width, height = w * s // scale, h * s // scale
        got = v.read(raw=True, width=width, height=height, layout="wang", mode="nearest", scale=scale,
                     origin=[tx * s, ty * s], edges=False)
        assert got.shape == want.shape
        diff = np.abs(got - want)
        assert np.array_equal(got, want), f"level {level}: {np.count_nonzero(diff)} pixels differ, max {diff.max()}"


@pytest.mark.parametrize("backend", BACKENDS)
def test_filtered_view_at_a_level_equals_the_cpu_plane_of_that_level(open_viewer, tmp_path, backend):
    """The chain sampler (trilinear with explicit gradients) drawn in the page: at scale 2^L every
    pixel's footprint is one texel of level L and its centre a texel centre, so the filtered view
    is the plane read from level L (the CLI's `plane --from --level L`, through the core's
    ChainSampler) up to float rounding of the bilinear weights."""
    config, mapping, (tx, ty), (w, h) = PLANES[0]
    v = open_viewer(backend)
    v.configure(**config, mapping=mapping)
    _, json_path = native_map(tmp_path, config)
    s = config["tile_size"]
    for level in (0, 1, 2):
        out = tmp_path / f"filtered{level}.npy"
        cli("plane", "--from", json_path, "--mapping", mapping, "--tiles", f"{w}x{h}", "--origin", f"{tx},{ty}",
            "--level", level, "-o", out)
        want = np.load(out).astype(np.float32)
        scale = 2**level
        got = v.read(raw=True, width=w * s // scale, height=h * s // scale, layout="wang", mode="filtered",
                     scale=scale, origin=[tx * s, ty * s], edges=False)
        assert got.shape == want.shape
        diff = float(np.abs(got - want).max())
        assert diff <= 1e-5, f"level {level}: max difference {diff}"


@pytest.mark.parametrize("backend", BACKENDS)
def test_periodic_panel_is_the_same_noise_repeated(open_viewer, backend):
    v = open_viewer(backend)
    info = v.configure(noise="perlin", cell_size=16, seed=9, colors=2, tile_size=32)
    _, wang, periodic = v.maps(v.request())
    side = info["side"]
    tex = chain_levels(periodic, side, info["levels"])[0]
    width, height = 256, 96
    origin = (-150, 77)
    got = v.read(raw=True, width=width, height=height, layout="pair", mode="nearest", scale=1, origin=list(origin))
    half = width // 2
    ys = (origin[1] + np.arange(height)) % side
    xs = (origin[0] + np.arange(half)) % side
    want = tex[np.ix_(ys, xs)]
    assert np.array_equal(got[:, half:], want)
    # The left panel shows the Wang plane at the same place: not the periodic texture.
    assert not np.array_equal(got[:, :half], want)


def strip_source_line(text):
    return "\n".join(line for line in text.splitlines() if "Specialised to" not in line)


def test_shaders_are_the_cli_exports_of_the_same_parameters(open_viewer, tmp_path):
    v = open_viewer("webgl2")
    config = dict(noise="perlin", cell_size=16, seed=5, colors=3, tile_size=32, fractal="fbm", octaves=2)
    v.configure(**config, mapping="md5", mapping_seed=11)
    sh = v.shaders(v.request())
    _, json_path = native_map(tmp_path, config)
    for lang, key in (("wgsl", "wgsl"), ("glsl-es", "glslEs")):
        want = cli("shader", "--lang", lang, "--from", json_path, "--mapping", "md5", "--mapping-seed", 11,
                   "--tables-binding", "1:0")
        assert strip_source_line(sh[key]) == strip_source_line(want), lang
        assert "const WN_MAPPING_SEED: u32 = 11u;" in sh["wgsl"]


@pytest.mark.parametrize("backend", BACKENDS)
def test_a_changed_parameter_changes_the_picture(open_viewer, backend):
    v = open_viewer(backend)
    view = dict(width=128, height=64, layout="pair", mode="nearest", scale=1, origin=[0, 0])
    v.configure(noise="perlin", cell_size=16, seed=1, colors=2, tile_size=32)
    first = v.read(**view)
    assert first[..., :3].std() > 10, "a flat picture"
    v.set(seed=2)
    assert not np.array_equal(v.read(**view), first)
    v.set(seed=1)
    assert np.array_equal(v.read(**view), first), "the same parameters draw the same picture"
    v.set(colors=3)
    k3 = v.read(**view)
    assert not np.array_equal(k3, first)
    with_edges = v.read(**view, edges=True)
    assert not np.array_equal(with_edges, k3)
    v.set(noise="worley", cell_size=4)
    assert not np.array_equal(v.read(**view), k3)


def test_a_refused_parameter_is_shown_and_the_viewer_recovers(open_viewer):
    v = open_viewer("webgl2")
    with pytest.raises(Exception, match="multiple of the cell size"):
        v.set(cell_size=48)
    assert "multiple of the cell size" in v.status()
    with pytest.raises(Exception, match="tile mapping"):
        v.set(cell_size=16, mapping="nonsense")
    info = v.set(mapping="md5")
    assert info["mapping"] == "md5"
    assert v.status() == "ready"
