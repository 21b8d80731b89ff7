"""wangnoise.dask: lazy planes in chunks equal wangnoise.render bit for bit, on any chunking and
on a dask.distributed cluster; Zarr v3 stores round-trip, carry their parameters, are written
atomically, and are the same as the CLI's."""

from __future__ import annotations

import doctest
import json
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import wangnoise

da = pytest.importorskip("dask.array", reason="wangnoise.dask needs dask: pip install 'wangnoise[dask]'")
zarr = pytest.importorskip("zarr")
import dask  # noqa: E402

import wangnoise.dask as wd  # noqa: E402

SMALL = dict(cell_size=8, tile_size=32)
WORLEY = dict(cell_size=8, tile_size=40)


def render_of(noise, shape, origin=(0, 0), **params):
    params.setdefault("addressing", "wang-plane")
    return wangnoise.render(noise, (shape[1], shape[0]), origin=origin, **params)


def test_docstring_examples():
    r = doctest.testmod(wd, extraglobs={"wangnoise": wangnoise}, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert r.attempted >= 10
    assert r.failed == 0


@pytest.mark.parametrize(
    "noise,params",
    [
        ("perlin", dict(SMALL)),
        ("worley", dict(cell_size=8, tile_size=64, metric="manhattan", seed=3)),
        ("gabor", dict(cell_size=16, tile_size=64, f0=0.05)),
        ("olano", dict(SMALL, fractal="fbm", octaves=3)),
        ("perlin-xor", dict(cell_size=8, addressing="unbounded")),
        ("better-gradient", dict(cell_size=8, addressing="periodic:96")),
        ("perlin", dict(SMALL, addressing="wang-map", colors=3)),
        ("perlin", dict(SMALL, mapping="md5", mapping_seed=9, colors=3)),
    ],
)
def test_plane_equals_render_bit_for_bit(noise, params):
    shape, origin = (157, 211), (-75, 33)
    want = render_of(noise, shape, origin, **params)
    for chunks in [(64, 64), (50, 211), (157, 1), "auto", ((100, 57), (3, 200, 8))]:
        a = wd.plane(noise, shape, chunks=chunks, origin=origin, **params)
        assert a.shape == shape and a.dtype == np.float32
        got = a.compute(scheduler="threads")
        assert got.dtype == np.float32
        np.testing.assert_array_equal(got, want)
        assert got.tobytes() == want.tobytes()


def test_default_is_the_wang_plane_of_plane():
    a = wd.plane("perlin", (256, 384), chunks=100).compute()
    np.testing.assert_array_equal(a, wangnoise.plane("perlin", tiles=(3, 2)))


def test_slices_render_only_their_chunks_and_equal_render():
    a = wd.plane("perlin", (4096, 4096), chunks=512, **SMALL)
    part = a[1000:1100, 3000:3333]
    (opt,) = dask.optimize(part)
    assert len(opt.__dask_graph__()) < 20  # the slice's chunks, not the plane's 64
    np.testing.assert_array_equal(part.compute(), render_of("perlin", (100, 333), (3000, 1000), **SMALL))


def test_map_source_equals_plane_from_map():
    m, meta = wangnoise.generate("worley", **WORLEY)
    for mapping in ("pcg", "perm:16"):
        a = wd.plane(m, (120, 200), meta=meta, chunks=(40, 70), origin=(80, -40), mapping=mapping)
        want = wangnoise.plane(m, meta, tiles=(5, 3), origin=(2, -1), mapping=mapping)
        np.testing.assert_array_equal(a.compute(), want)
        # Invariant 1 through the dask path: the map's plane is the direct plane.
        d = wd.plane("worley", (120, 200), chunks=64, origin=(80, -40), mapping=mapping, **WORLEY)
        np.testing.assert_array_equal(a.compute(), d.compute())


def test_threads_and_workers_do_not_change_bytes():
    a = wd.plane("gabor", (200, 300), chunks=64, cell_size=16, tile_size=64)
    want = a.compute(scheduler="sync")
    for n in (1, 2, 3):
        wangnoise.set_num_threads(n)
        assert a.compute(scheduler="threads").tobytes() == want.tobytes()


@pytest.fixture
def cluster():
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=40
    ) as c, distributed.Client(c) as client:
        yield client


def test_distributed_cluster_of_two_workers(cluster, tmp_path):
    assert len(cluster.scheduler_info()["workers"]) == 2
    a = wd.plane("perlin", (300, 500), chunks=64, fractal="fbm", octaves=3, **SMALL)
    got = cluster.compute(a).result()
    np.testing.assert_array_equal(got, render_of("perlin", (300, 500), fractal="fbm", octaves=3, **SMALL))
    # Both workers rendered chunks (40 tasks on two single-threaded workers).
    futures = cluster.compute(a.to_delayed().ravel().tolist())
    cluster.gather(futures)
    holders = {w for ws in cluster.who_has(futures).values() for w in ws}
    assert len(holders) == 2
    # A map's plane: the map travels to the workers once, as one key of the graph.
    m, meta = wangnoise.generate("perlin", **SMALL)
    p = wd.plane(m, (128, 192), meta=meta, chunks=50)
    np.testing.assert_array_equal(cluster.compute(p).result(), wangnoise.plane(m, meta, tiles=(6, 4)))
    # And a store written by the cluster's workers.
    path = wd.to_zarr(tmp_path / "d.zarr", "perlin", (300, 500), chunks=128, **SMALL)
    np.testing.assert_array_equal(zarr.open_array(path, mode="r")[:], render_of("perlin", (300, 500), **SMALL))


def test_to_zarr_round_trip_and_attributes(tmp_path):
    params = dict(fractal="fbm", octaves=3, seed=11, mapping="perm:32", **SMALL)
    path = wd.to_zarr(tmp_path / "p.zarr", "perlin", (333, 517), chunks=(128, 100), origin=(-1000, 77), **params)
    assert path == tmp_path / "p.zarr"
    z = zarr.open_array(path, mode="r")
    assert z.shape == (333, 517) and z.chunks == (128, 100) and z.dtype == np.float32
    assert z.metadata.zarr_format == 3 and z.metadata.dimension_names == ("y", "x")
    assert [type(c).__name__ for c in z.metadata.codecs] == ["BytesCodec", "ZstdCodec"]
    want = render_of("perlin", (333, 517), (-1000, 77), **params)
    np.testing.assert_array_equal(z[:], want)
    a = z.attrs["wangnoise"]
    assert a["format"] == "wangnoise-zarr" and a["version"] == 1
    assert a["origin"] == [-1000, 77] and a["addressing"] == "wang-plane" and a["mapping"] == "perm:32"
    # The noise object is the sidecar's, for the same parameters.
    _, meta = wangnoise.generate("perlin", fractal="fbm", octaves=3, seed=11, **SMALL)
    assert a["noise"] == meta["noise"] and a["band"] == meta["band"] and a["cell_size"] == meta["cell_size"]
    # A random sample of chunks rendered again from the attributes alone.
    rng = np.random.default_rng(5)
    for _ in range(6):
        i, j = int(rng.integers(0, 3)), int(rng.integers(0, 6))
        rows, cols = slice(128 * i, min(128 * (i + 1), 333)), slice(100 * j, min(100 * (j + 1), 517))
        np.testing.assert_array_equal(wd.rerender(z.attrs, rows, cols), z[rows, cols])
    noise, p = wd.params_from_attrs(z.attrs)
    np.testing.assert_array_equal(wd.plane(noise, z.shape, chunks=200, **p).compute(), z[:])
    # Read back lazily.
    arr, attrs = wd.open_zarr(path)
    assert arr.chunksize == (128, 100) and attrs == a
    np.testing.assert_array_equal(arr.compute(), want)


def test_to_zarr_chunkings_give_the_same_values(tmp_path):
    a = wd.to_zarr(tmp_path / "a.zarr", "worley", (250, 260), chunks=64, **WORLEY)
    b = wd.to_zarr(tmp_path / "b.zarr", "worley", (250, 260), chunks=(250, 13), **WORLEY)
    za, zb = zarr.open_array(a, mode="r"), zarr.open_array(b, mode="r")
    assert za[:].tobytes() == zb[:].tobytes()
    assert za.attrs.asdict() == zb.attrs.asdict()


def leftovers(folder: pathlib.Path, name: str) -> list:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(f".{name}."))


def test_to_zarr_is_atomic(tmp_path, monkeypatch):
    target = tmp_path / "x.zarr"
    calls = {"n": 0}
    real = wd._render_chunk

    def failing(*args):
        calls["n"] += 1
        if calls["n"] == 5:
            raise RuntimeError("worker lost")
        return real(*args)

    monkeypatch.setattr(wd, "_render_chunk", failing)
    with pytest.raises(RuntimeError, match="worker lost"):
        wd.to_zarr(target, "perlin", (256, 256), chunks=32)
    assert not target.exists() and leftovers(tmp_path, "x.zarr") == []
    monkeypatch.setattr(wd, "_render_chunk", real)
    # A finished store replaces an older one whole.
    wd.to_zarr(target, "perlin", (64, 64), chunks=32, seed=1)
    wd.to_zarr(target, "worley", (100, 50), chunks=25)
    z = zarr.open_array(target, mode="r")
    assert z.shape == (100, 50) and z.attrs["wangnoise"]["noise"]["kind"] == "worley"
    assert sorted(os.listdir(target / "c")) == [str(i) for i in range(4)]
    assert leftovers(tmp_path, "x.zarr") == []


def test_to_zarr_refuses_what_it_would_destroy(tmp_path):
    (tmp_path / "folder.zarr").mkdir()
    (tmp_path / "folder.zarr" / "keep.txt").write_text("mine")
    (tmp_path / "file.zarr").write_text("mine")
    for name in ("folder.zarr", "file.zarr"):
        with pytest.raises(ValueError, match="not a Zarr v3 store"):
            wd.to_zarr(tmp_path / name, "perlin", 64)
    assert (tmp_path / "folder.zarr" / "keep.txt").read_text() == "mine"
    with pytest.raises(FileNotFoundError, match="does not exist"):
        wd.to_zarr(tmp_path / "no" / "x.zarr", "perlin", 64)
    with pytest.raises(ValueError, match="regular chunks"):
        wd.to_zarr(tmp_path / "r.zarr", "perlin", (100, 100), chunks=((30, 70), (50, 50)))
    assert not (tmp_path / "r.zarr").exists()


@pytest.mark.parametrize(
    "call,exc,match",
    [
        (lambda: wd.plane("perlin", (0, 10)), ValueError, "invalid shape"),
        (lambda: wd.plane("perlin", (10, 2.5)), ValueError, "invalid shape"),
        (lambda: wd.plane("perlin", "big"), ValueError, "invalid shape"),
        (lambda: wd.plane("perlin", 64, chunks=(0, 5)), ValueError, "invalid chunks"),
        (lambda: wd.plane("perlin", 64, origin=(1, "a")), ValueError, "invalid origin"),
        (lambda: wd.plane("nope", 64), ValueError, "nope"),
        (lambda: wd.plane("perlin", 64, f0=0.1), TypeError, "f0 is a parameter of gabor"),
        (lambda: wd.plane("gabor", 64, f0=-1), ValueError, r"f0=\.\.\."),
        (lambda: wd.plane("perlin", 64, addressing="periodic:x"), ValueError, "invalid addressing"),
        (lambda: wd.plane("perlin", 64, mapping="nope"), ValueError, "nope"),
        (lambda: wd.plane("perlin", 64, addressing="unbounded", mapping="md5"), TypeError, "wang-plane only"),
        (lambda: wd.plane("perlin", 64, no_such=1), TypeError, r"plane\(\) got an unexpected keyword argument 'no_such'"),
        (lambda: wd.plane("perlin", 64, meta={}), TypeError, "takes no meta"),
        (lambda: wd.plane(np.zeros((4, 4), np.float32), 64), TypeError, "needs the map's sidecar"),
        # Beyond where 32-bit cell indices are exact (2^30 cells of 16 px each way).
        (lambda: wd.plane("perlin", 64, origin=(2**34, 0)), ValueError, "invalid coordinate"),
        (lambda: wd.plane("perlin", (10, 2**35)), ValueError, "invalid coordinate"),
    ],
)
def test_bad_input_is_refused_before_any_work(call, exc, match):
    with pytest.raises(exc, match=match):
        call()


def test_huge_lazy_planes_cost_nothing_until_computed():
    a = wd.plane("perlin", (2**20, 2**20), chunks=4096)  # 4 TiB as float32, 65536 chunks
    assert a.nbytes == 4 * 2**40 and a.numblocks == (256, 256)
    np.testing.assert_array_equal(
        a[2**19 : 2**19 + 7, 12345:12360].compute(), render_of("perlin", (7, 15), (12345, 2**19))
    )


def test_dataarray_has_pixel_coordinates():
    pytest.importorskip("xarray")
    d = wd.dataarray("worley", (40, 60), origin=(-30, 200), chunks=16, **WORLEY)
    assert d.dims == ("y", "x") and int(d.x[0]) == -30 and int(d.y[0]) == 200
    np.testing.assert_array_equal(d.sel(x=slice(-10, 9), y=slice(210, 219)).values,
                                  render_of("worley", (10, 20), (-10, 210), **WORLEY))
    assert d.attrs["noise"]["kind"] == "worley"


def test_import_without_dask_names_the_extra():
    code = (
        "import sys\n"
        "for m in ('dask', 'dask.array', 'distributed', 'zarr', 'xarray'): sys.modules[m] = None\n"
        "import wangnoise\n"
        "assert wangnoise.render('perlin', 8).shape == (8, 8)\n"
        "try:\n"
        "    import wangnoise.dask\n"
        "except ImportError as e:\n"
        "    print(e)\n"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    assert "pip install 'wangnoise[dask]'" in r.stdout


# --- The CLI's stores -------------------------------------------------------------------------


def test_cli_store_is_read_by_zarr_and_equals_render(cli, tmp_path):
    out = tmp_path / "cli.zarr"
    args = ["plane", "perlin", "--tiles", "5x3", "--origin", "-2,7", "--chunk", "100x64",
            "--cell-size", "8", "--tile-size", "32", "--fractal", "fbm", "--octaves", "3", "--mapping", "md5"]
    r = cli.run(*args, "-o", out)
    assert "4 chunks of 100x64" in r.stdout
    z = zarr.open_array(out, mode="r")
    assert z.shape == (96, 160) and z.chunks == (64, 100)
    params = dict(cell_size=8, tile_size=32, fractal="fbm", octaves=3, mapping="md5")
    want = render_of("perlin", (96, 160), (-64, 224), **params)
    np.testing.assert_array_equal(z[:], want)
    # The same attributes and values as the Python package's store of the same plane.
    py = wd.to_zarr(tmp_path / "py.zarr", "perlin", (96, 160), chunks=(64, 100), origin=(-64, 224), **params)
    zp = zarr.open_array(py, mode="r")
    assert zp.attrs.asdict() == z.attrs.asdict()
    np.testing.assert_array_equal(zp[:], z[:])
    np.testing.assert_array_equal(wd.rerender(z.attrs, slice(10, 90), slice(0, 160)), z[10:90, :])


def test_cli_store_from_a_map(cli, tmp_path):
    cli.run("generate", "worley", "--cell-size", "8", "--tile-size", "40", "-o", tmp_path / "m.npy")
    out = tmp_path / "m.zarr"
    cli.run("plane", "--from", tmp_path / "m.json", "--tiles", "4x3", "--chunk", "50x50", "-o", out)
    m, meta = wangnoise.load_map(tmp_path / "m.json")
    z = zarr.open_array(out, mode="r")
    np.testing.assert_array_equal(z[:], wangnoise.plane(m, meta, tiles=(4, 3)))
    assert z.attrs["wangnoise"]["map"]["encoding"] == meta["value"]["encoding"]
    # A float map's store renders again from its attributes (invariant 1).
    np.testing.assert_array_equal(wd.rerender(z.attrs, (0, 120), (0, 160)), z[:])
    # The Python package's store from the same map has the same attributes.
    py = wd.to_zarr(tmp_path / "py.zarr", m, (120, 160), meta=meta, chunks=50)
    assert zarr.open_array(py, mode="r").attrs.asdict() == z.attrs.asdict()


def test_cli_store_bytes_do_not_depend_on_threads(cli, tmp_path):
    stores = []
    for n in ("1", "2"):
        out = tmp_path / f"t{n}.zarr"
        env = dict(os.environ, RAYON_NUM_THREADS=n)
        subprocess.run([cli.path, "plane", "gabor", "--tiles", "3x2", "--chunk", "64x64", "-o", str(out)],
                       env=env, check=True, capture_output=True, timeout=120)
        stores.append({p.relative_to(out).as_posix(): p.read_bytes() for p in out.rglob("*") if p.is_file()})
    assert stores[0] == stores[1] and len(stores[0]) == 1 + 4 * 6
