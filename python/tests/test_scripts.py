"""The example and the benchmark run (the benchmark's numbers are not checked: not a timed test)."""

from __future__ import annotations

import pathlib
import runpy
import subprocess
import sys

import numpy as np
import pytest

HERE = pathlib.Path(__file__).resolve().parent.parent


def test_example_textures():
    ex = runpy.run_path(str(HERE / "examples" / "tiled_texture.py"))
    tiles, meta, plane, edges, periodic = ex["make_textures"]()
    assert tiles.shape == (512, 512) and plane.shape == (1024, 2048) and periodic.shape == plane.shape
    assert edges.shape == (8, 16, 4)
    # The periodic texture repeats every 512 px; the plane does not.
    assert (periodic[:, :512] == periodic[:, 512:1024]).all()
    assert not (plane[:, :512] == plane[:, 512:1024]).all()
    assert ex["edge_overlay"](edges[:2, :2], 128).shape == (256, 256, 4)


def test_example_plots(tmp_path):
    pytest.importorskip("matplotlib", reason="matplotlib is not installed (pip install matplotlib to run this)")
    out = tmp_path / "tex.png"
    subprocess.run([sys.executable, str(HERE / "examples" / "tiled_texture.py"), "--out", str(out)], check=True,
                   timeout=300)
    assert out.stat().st_size > 10000


def test_benchmark_runs():
    r = subprocess.run([sys.executable, str(HERE / "benchmarks" / "bench_threads.py"), "--quick"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "Python threads" in r.stdout and "sample perlin at random points" in r.stdout
    rows = [line for line in r.stdout.splitlines() if line.endswith("x")]
    assert len(rows) == 9
    for line in rows:
        numbers = [float(v) for v in line.split()[:-1] if v.replace(".", "").isdigit()]
        assert len(numbers) >= 2 and all(np.isfinite(v) and v > 0 for v in numbers), line


def test_zarr_benchmark_runs(tmp_path):
    pytest.importorskip("distributed", reason="needs the dask extra: pip install 'wangnoise[dask]'")
    pytest.importorskip("psutil")
    out = tmp_path / "b.zarr"
    r = subprocess.run([sys.executable, str(HERE / "benchmarks" / "bench_zarr.py"), "--quick", "--out", str(out)],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    import json

    report = json.loads(r.stdout.strip().splitlines()[-1])
    assert report["chunks_checked"] == 4 and report["size"] == 1024 and not out.exists()
    assert all(report[k] > 0 for k in ("seconds", "ns_per_pixel", "render_ns_per_pixel", "peak_rss_MiB"))
