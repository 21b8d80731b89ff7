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
    ap.add_argument("--only", action="append", default=[], help="only the cases whose names contain this (repeatable)")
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
            r = run_bench(page, f"http://127.0.0.1:{httpd.server_address[1]}", site, a.width, a.height, a.runs, 3_600_000, a.only)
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
    ours = "direct Perlin, ours (specialised)"
    hashed = "direct perlin-hash (arithmetic hash, nothing bound), ours"
    cnoise = "direct Perlin, glsl-noise cnoise"
    ratios = [
        ("our direct Perlin / glsl-noise cnoise", ours, cnoise, "<= 1.5"),
        ("our direct perlin-hash / glsl-noise cnoise", hashed, cnoise, "<= 1.5"),
        ("Gabor / our Perlin", "direct Gabor, ours", ours, "<= 4"),
        ("Worley / our Perlin", "direct Worley, ours", ours, "<= 4"),
        ("Wang sampler / textureGrad, 1 read", "Wang sampler wn_texture_grad, 1 read", "textureGrad(), 1 read", "<= 1.5"),
        ("Wang sampler / textureGrad, 16 reads", "Wang sampler wn_texture_grad, 16 reads", "textureGrad(), 16 reads", "<= 1.2"),
        ("Wang sampler through one tile block / textureGrad, 16 reads", "Wang sampler through one tile block, 16 reads",
         "textureGrad(), 16 reads", "<= 1.2"),
        ("textureGrad / texture, 1 read", "textureGrad(), 1 read", "texture(), 1 read", ""),
    ]
    print("\n| ratio | value | target |")
    print("|---|---|---|")
    for label, a, b, target in ratios:
        if a in by and b in by:  # both run (--only)
            print(f"| {label} | {by[a]['frame'] / by[b]['frame']:.2f} | {target} |")
    worst = max(c["first"] for c in r["results"])
    print(f"| slowest compile (first draw of 1 pixel), ms | {worst:.0f} | < 1000 |")


if __name__ == "__main__":
    main()
