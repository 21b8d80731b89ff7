#!/usr/bin/env python3
"""Browser benchmark: tests/browser/bench.js in headless Chromium (SwiftShader), full size; prints
a markdown table with ratios for docs/PERFORMANCE.md. Needs what the browser tests need
(scripts/test.sh installs it) and the release CLI.

Usage: target/pyenv/bin/python scripts/browser_bench.py [--width 1024 --height 512 --runs 5]"""

import argparse
import functools
import http.server
import pathlib
import shutil
import sys
import tempfile
import threading

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "browser"))
import browser_support as conftest  # noqa: E402
from pages import run_bench  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--width", type=int, default=1024)
    ap.add_argument("--height", type=int, default=512)
    ap.add_argument("--runs", type=int, default=5)
    a = ap.parse_args()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory() as tmp:
        site = pathlib.Path(tmp)
        conftest.run_setup(conftest.snippets()["setup"], site)
        (site / "node_modules").symlink_to(conftest.NODE_MODULES)
        for f in conftest.HERE.glob("*.js"):
            shutil.copy(f, site / f.name)
        (site / "favicon.ico").write_bytes(b"")
        httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(conftest._Quiet, directory=tmp))
        threading.Thread(target=httpd.serve_forever, daemon=True).start()
        with sync_playwright() as p:
            b = p.chromium.launch(executable_path=shutil.which("chromium"), args=conftest.CHROMIUM_ARGS)
            page = b.new_page()
            page.errors = []
            page.on("pageerror", lambda e: page.errors.append(str(e)))
            r = run_bench(page, f"http://127.0.0.1:{httpd.server_address[1]}", site, a.width, a.height, a.runs, 3_600_000)
            version = b.version
            b.close()
        httpd.shutdown()
    report(r, version)


def report(r, version):
    by = {c["name"]: c for c in r["results"]}
    px = r["width"] * r["height"]
    print(f"Chromium {version} headless, WebGL2 on {r['renderer']}; {r['width']}x{r['height']} target, "
          f"{r['runs']} rounds of every program in turn, the fastest frame of each (median in brackets); map filtering {'trilinear' if r['linear'] else 'nearest'}\n")
    print("| program | compile: first draw, 1 px, ms | frame ms (median) | ns/pixel | Msamples/s |")
    print("|---|---|---|---|---|")
    for c in r["results"]:
        print(f"| {c['name']} | {c['first']:.0f} | {c['frame']:.1f} ({c['median']:.1f}) | {c['nsPerPixel']:.1f} | {px / c['frame'] / 1e3:.1f} |")
    for c in r["webgpu"]:
        print(f"| {c['name']} (WebGPU createRenderPipelineAsync) | {c['pipeline']:.0f} | | | |")
    ratio = lambda a, b: by[a]["frame"] / by[b]["frame"]  # noqa: E731
    ours = "direct Perlin, ours (specialised)"
    print("\n| ratio | value | target |")
    print("|---|---|---|")
    print(f"| our direct Perlin / glsl-noise cnoise | {ratio(ours, 'direct Perlin, glsl-noise cnoise'):.2f} | <= 1.5 |")
    hashed = "direct perlin-hash (arithmetic hash, nothing bound), ours"
    print(f"| our direct perlin-hash / glsl-noise cnoise | {ratio(hashed, 'direct Perlin, glsl-noise cnoise'):.2f} | <= 1.5 |")
    print(f"| Gabor / our Perlin | {ratio('direct Gabor, ours', ours):.2f} | <= 4 |")
    print(f"| Worley / our Perlin | {ratio('direct Worley, ours', ours):.2f} | <= 4 |")
    print(f"| Wang sampler / textureGrad, 1 read | {ratio('Wang sampler wn_texture_grad, 1 read', 'textureGrad(), 1 read'):.2f} | <= 1.5 |")
    print(f"| Wang sampler / textureGrad, 16 reads | {ratio('Wang sampler wn_texture_grad, 16 reads', 'textureGrad(), 16 reads'):.2f} | <= 1.2 |")
    print(f"| textureGrad / texture, 1 read | {ratio('textureGrad(), 1 read', 'texture(), 1 read'):.2f} | |")
    worst = max(c["first"] for c in r["results"])
    print(f"| slowest compile (first draw of 1 pixel), ms | {worst:.0f} | < 1000 |")


if __name__ == "__main__":
    main()
