"""Thread scaling of the Python package: ns per sample on 1 and more threads.

    python benchmarks/bench_threads.py            # 2048 x 2048 images, 4 Mi points, 5 runs each
    python benchmarks/bench_threads.py --quick    # tiny sizes, one run (a smoke test)

Three ways to use the cores:
  * "core threads": one call, the core's worker threads (wangnoise.set_num_threads(n));
  * "Python threads": n Python threads, each making single-threaded calls at once, which
    only scales because every call releases the GIL;
and the same workloads as the peer table in /work/shared/TOOLCHAIN.md (2048 x 2048 float32,
feature size 32 px). Prints the best of the runs, thread counts interleaved. Not a test:
numbers depend on the machine and on what else runs on it.
"""

from __future__ import annotations

import argparse
import os
import threading
import time

import numpy as np

import wangnoise


def timed(fn) -> float:
    t = time.perf_counter()
    fn()
    return time.perf_counter() - t


def best_of(run, counts, runs: int) -> list[float]:
    """The least time of `runs` for each thread count, the counts interleaved run by run so
    that other work on the machine hits them alike (the least is the least disturbed)."""
    best = {n: float("inf") for n in counts}
    for n in counts:
        run(n)  # warm up (tables, pages, thread pools)
    for _ in range(runs):
        for n in counts:
            best[n] = min(best[n], run(n))
    return [best[n] for n in counts]


def in_python_threads(fn, n: int) -> float:
    """Wall time of n Python threads each running fn once, started together."""
    barrier = threading.Barrier(n + 1)

    def work():
        barrier.wait()
        fn()

    threads = [threading.Thread(target=work) for _ in range(n)]
    for t in threads:
        t.start()
    barrier.wait()
    t0 = time.perf_counter()
    for t in threads:
        t.join()
    return time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="tiny sizes, one run: checks the script works")
    ap.add_argument("--threads", type=int, default=os.cpu_count() or 2, help="the most threads to try")
    args = ap.parse_args()
    side = 256 if args.quick else 2048
    points = 1 << (14 if args.quick else 22)
    runs = 1 if args.quick else 7
    counts = sorted({1, 2, args.threads})
    rng = np.random.default_rng(0)
    pts = rng.uniform(-1e5, 1e5, size=(points, 2))

    workloads = {
        "render perlin (unbounded)": (side * side, lambda: wangnoise.render("perlin", side, cell_size=32)),
        "plane perlin (Wang plane, direct)": (
            side * side,
            lambda: wangnoise.plane("perlin", cell_size=32, tile_size=side // 8, tiles=8),
        ),
        "render perlin fBm 4 octaves": (
            side * side,
            lambda: wangnoise.render("perlin", side, cell_size=32, fractal="fbm", octaves=4),
        ),
        "render worley F1": (side * side, lambda: wangnoise.render("worley", side, cell_size=32)),
        "sample perlin at random points": (points, lambda: wangnoise.sample("perlin", pts, cell_size=32)),
    }
    tiles, meta = wangnoise.generate("perlin", cell_size=32, tile_size=side // 8)
    workloads["plane from a map (nearest)"] = (side * side, lambda: wangnoise.plane(tiles, meta, tiles=8))

    print(f"wangnoise {wangnoise.__version__}, {os.cpu_count()} CPUs, images {side}x{side}, "
          f"{points} points, best of {runs}; load average before: {os.getloadavg()[0]:.2f}")
    print("ns per sample, one call on the core's worker threads:")
    print(f"  {'workload':36s}" + "".join(f"{n:>4d} thr" for n in counts) + "   speed-up")
    for name, (n_samples, fn) in workloads.items():

        def core_threads(n, fn=fn):
            wangnoise.set_num_threads(n)
            return timed(fn)

        row = [t / n_samples * 1e9 for t in best_of(core_threads, counts, runs)]
        print(f"  {name:36s}" + "".join(f"{v:8.2f}" for v in row) + f"   {row[0] / row[-1]:5.2f}x")
    wangnoise.set_num_threads(None)

    print("ns per sample, n Python threads at once, each call single-threaded (GIL released):")
    print(f"  {'workload':36s}" + "".join(f"{n:>4d} thr" for n in counts) + "   speed-up")
    wangnoise.set_num_threads(1)
    for name in ("render perlin (unbounded)", "render worley F1", "sample perlin at random points"):
        n_samples, fn = workloads[name]
        walls = best_of(lambda n, fn=fn: in_python_threads(fn, n), counts, runs)
        row = [wall / (n * n_samples) * 1e9 for wall, n in zip(walls, counts)]
        print(f"  {name:36s}" + "".join(f"{v:8.2f}" for v in row) + f"   {row[0] / row[-1]:5.2f}x")
    wangnoise.set_num_threads(None)
    print(f"load average after: {os.getloadavg()[0]:.2f} (other work on the machine skews the numbers)")


if __name__ == "__main__":
    main()
