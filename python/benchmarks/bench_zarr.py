"""A plane bigger than memory written to Zarr: its time, its peak memory, and a check.

    python benchmarks/bench_zarr.py --size 65536 --workers 2 --out /tmp/big.zarr   # 16 GiB
    python benchmarks/bench_zarr.py --size 65536 --cli target/release/wangnoise --out /tmp/cli.zarr
    python benchmarks/bench_zarr.py --quick                                         # a smoke test

Writes a ``size x size`` float32 Perlin plane (the default parameters, Wang-plane addressing)
with ``wangnoise.dask.to_zarr`` on a ``dask.distributed`` LocalCluster of ``--workers``
single-threaded worker processes (each with RAYON_NUM_THREADS=1, so one chunk uses one core),
or with the CLI (``--cli``: ``plane perlin -o out.zarr``, all cores). Reports:

  * the wall time and ns per pixel, against the single-process rate of ``wangnoise.render``
    (in memory, all cores, a 8192 x 8192 region), as a ratio;
  * the peak resident memory, summed over the processes (this one, the workers and the
    scheduler; the CLI alone with --cli), sampled every 0.1 s;
  * the store's size on disk;
  * a check: ``--check`` random chunks read back equal ``wangnoise.dask.rerender`` of the
    same region from the store's attributes alone (bit for bit).

The store is deleted afterwards unless ``--keep``. Not a test: times depend on the machine and
on what else runs on it.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import threading
import time

import numpy as np

import wangnoise


def tree_rss(pids) -> int:
    import psutil

    total = 0
    for pid in pids:
        try:
            p = psutil.Process(pid)
            procs = [p] + p.children(recursive=True)
        except psutil.NoSuchProcess:
            continue
        for q in procs:
            try:
                total += q.memory_info().rss
            except psutil.NoSuchProcess:
                pass
    return total


class PeakSampler:
    """Samples the summed RSS of process trees every `every` seconds; `.peak` in bytes."""

    def __init__(self, pids, every=0.1):
        self.pids, self.every, self.peak = list(pids), every, 0
        self._stop = threading.Event()
        self._t = threading.Thread(target=self._run, daemon=True)

    def _run(self):
        while not self._stop.is_set():
            self.peak = max(self.peak, tree_rss(self.pids))
            self._stop.wait(self.every)

    def __enter__(self):
        self._t.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._t.join()
        self.peak = max(self.peak, tree_rss(self.pids))


def render_rate(side: int, runs: int) -> float:
    """ns per pixel of wangnoise.render of a side x side region, in memory, all cores (best)."""
    best = float("inf")
    wangnoise.render("perlin", 256, addressing="wang-plane")
    for _ in range(runs):
        t = time.perf_counter()
        wangnoise.render("perlin", side, addressing="wang-plane")
        best = min(best, time.perf_counter() - t)
    return best / side**2 * 1e9


def disk_bytes(path: str) -> int:
    return sum(os.path.getsize(os.path.join(d, f)) for d, _, fs in os.walk(path) for f in fs)


def check(path: str, n: int, seed: int = 0) -> int:
    import zarr

    import wangnoise.dask as wd

    z = zarr.open_array(path, mode="r")
    rng = np.random.default_rng(seed)
    (h, w), (ch, cw) = z.shape, z.chunks
    for _ in range(n):
        i, j = int(rng.integers(0, -(-h // ch))), int(rng.integers(0, -(-w // cw)))
        rows, cols = slice(i * ch, min((i + 1) * ch, h)), slice(j * cw, min((j + 1) * cw, w))
        if not np.array_equal(wd.rerender(z.attrs, rows, cols), z[rows, cols]):
            raise SystemExit(f"chunk ({i}, {j}) of {path} differs from its re-rendering")
    return n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=65536, help="plane side in pixels (default 65536: 16 GiB)")
    ap.add_argument("--chunk", type=int, default=1024, help="chunk side in pixels (default 1024)")
    ap.add_argument("--workers", type=int, default=2, help="dask worker processes (default 2)")
    ap.add_argument("--cli", help="write with this wangnoise binary instead of dask")
    ap.add_argument("--out", default="bench.zarr", help="the store (deleted afterwards unless --keep)")
    ap.add_argument("--check", type=int, default=16, help="random chunks re-rendered and compared")
    ap.add_argument("--rate-side", type=int, default=8192, help="side of the render-rate region")
    ap.add_argument("--keep", action="store_true")
    ap.add_argument("--quick", action="store_true", help="tiny sizes (a smoke test)")
    a = ap.parse_args()
    if a.quick:
        a.size, a.chunk, a.rate_side, a.check = 1024, 256, 512, 4
    if os.path.exists(a.out):
        raise SystemExit(f"{a.out} exists: choose another --out")

    rate = render_rate(a.rate_side, 1 if a.quick else 3)
    pixels = a.size**2
    if a.cli:
        if a.size % 128:
            raise SystemExit("--cli needs a size that is a multiple of the 128-px tile")
        t = a.size // 128
        cmd = [a.cli, "plane", "perlin", "--tiles", f"{t}x{t}", "--chunk", f"{a.chunk}x{a.chunk}", "-o", a.out]
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)
        with PeakSampler([proc.pid]) as peak:
            out, _ = proc.communicate()
        seconds = time.perf_counter() - t0
        if proc.returncode:
            raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode})")
        how = f"CLI, {os.cpu_count()} threads"
    else:
        import dask
        import distributed

        import wangnoise.dask as wd

        with distributed.LocalCluster(
            n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None,
            silence_logs=40, env={"RAYON_NUM_THREADS": "1"}, memory_limit=0,
        ) as cluster, distributed.Client(cluster) as client:
            pids = [os.getpid()] + list(client.run(os.getpid).values())
            with dask.config.set({"distributed.worker.memory.target": False}):
                t0 = time.perf_counter()
                with PeakSampler(pids) as peak:
                    wd.to_zarr(a.out, "perlin", (a.size, a.size), chunks=a.chunk)
                seconds = time.perf_counter() - t0
        how = f"dask, {a.workers} worker process(es) x 1 thread"
    stored = disk_bytes(a.out)
    checked = check(a.out, a.check)
    if not a.keep:
        shutil.rmtree(a.out)
    ns = seconds / pixels * 1e9
    report = {
        "how": how,
        "size": a.size,
        "chunk": a.chunk,
        "raw_GiB": round(pixels * 4 / 2**30, 3),
        "stored_GiB": round(stored / 2**30, 3),
        "seconds": round(seconds, 2),
        "ns_per_pixel": round(ns, 3),
        "render_ns_per_pixel": round(rate, 3),
        "ratio_to_render": round(ns / rate, 2),
        "peak_rss_MiB": round(peak.peak / 2**20, 1),
        "chunks_checked": checked,
    }
    print(json.dumps(report))


if __name__ == "__main__":
    sys.exit(main())
