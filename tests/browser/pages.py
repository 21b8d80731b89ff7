"""The benchmark page's files and runner, shared by test_bench.py and scripts/browser_bench.py."""

import json

from browser_support import wangnoise

BENCH_NOISES = ("perlin", "perlin-hash", "olano", "gabor", "worley")


def bench_files(site):
    """Maps and specialised includes (GLSL ES and WGSL) of each benchmarked noise, under bench/."""
    d = site / "bench"
    if d.exists():
        return
    d.mkdir()
    for noise in BENCH_NOISES:
        wangnoise(site, "generate", noise, "-o", f"bench/{noise}.npy")
        for lang, ext in (("glsl-es", "glsl"), ("wgsl", "wgsl")):
            wangnoise(site, "shader", "--lang", lang, "--from", f"bench/{noise}.json", "-o", f"bench/{noise}.{ext}")
    wangnoise(site, "shader", "--lang", "glsl-es", "--from", "bench/olano.json", "--tables-out", "bench/olano_tables.npy")


PAGE = """<!doctype html><html><body><script type="module">
import { runBench } from '/bench.js';
try {
  window.wnResult = await runBench(ARGS);
  window.wnDone = true;
} catch (e) { window.wnError = String(e.stack || e); }
</script></body></html>"""


def run_bench(page, server, site, width, height, runs, timeout_ms=600_000, only=()):
    """tests/browser/bench.js's results; `only`: the cases whose names contain one of these."""
    bench_files(site)
    args = json.dumps({"width": width, "height": height, "runs": runs, "only": list(only)})
    (site / "bench.html").write_text(PAGE.replace("ARGS", args))
    page.goto(f"{server}/bench.html")
    page.wait_for_function("window.wnDone === true || window.wnError !== undefined", timeout=timeout_ms)
    err = page.evaluate("window.wnError")
    assert err is None and not page.errors, f"{err}\n" + "\n".join(page.errors)
    return page.evaluate("window.wnResult")
