"""Frame times of the viewer in headless Chromium (the numbers of docs/PERFORMANCE.md, "The
browser viewer"): for each backend, layout and sampling mode, `wnViewer.measure(n)` draws n
frames of the view back to back and waits for the GPU. A measurement, not a test.

Usage (from the repository root, after ./scripts/build-web.sh and a release build of the CLI):
  target/pyenv/bin/python web/measure.py [--frames N] [--size 1280x720] [--filtered]
          [--backend webgl2|webgpu ...] [--gpu]
--gpu leaves out the SwiftShader flags, for a machine with a real GPU (Chromium's own choice).
"""

import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent / "tests"))
from conftest import BIN, CHROMIUM_ARGS, WEB  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--frames", type=int, default=30)
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--filtered", action="store_true", help="also the chain sampler (slow to compile on SwiftShader)")
    ap.add_argument("--backend", action="append", choices=["webgl2", "webgpu"])
    ap.add_argument("--gpu", action="store_true")
    ap.add_argument("--noise", default="perlin")
    a = ap.parse_args()
    from playwright.sync_api import sync_playwright

    srv = subprocess.Popen([str(BIN), "view", "--port", "0", "--no-open", "--dir", str(WEB)], stdout=subprocess.PIPE, text=True)
    url = srv.stdout.readline().split()[2]
    args = [x for x in CHROMIUM_ARGS if not a.gpu or x in ("--headless=new", "--no-sandbox", "--enable-unsafe-webgpu")]
    results = []
    try:
        with sync_playwright() as pw:
            b = pw.chromium.launch(executable_path=shutil.which("chromium"), args=args)
            for backend in a.backend or ["webgl2", "webgpu"]:
                for sampling in ["nearest"] + (["filtered"] if a.filtered else []):
                    page = b.new_page()
                    page.set_default_timeout(600_000)
                    q = f"backend={backend}&continuous=0&size={a.size}&sampling={sampling}&noise={a.noise}"
                    if backend == "webgpu":
                        q += "&offscreen=1"
                    t0 = time.time()
                    page.goto(f"{url}index.html?{q}")
                    page.evaluate("window.wnViewer.ready")
                    info = page.evaluate("window.wnViewer.state.backend.renderer")
                    compile_s = page.evaluate(f"""(async () => {{
                        const t = performance.now();
                        await window.wnViewer.read({{width: 8, height: 8, mode: "{sampling}"}});
                        return (performance.now() - t) / 1000; }})()""")
                    for layout in ["wang", "pair"]:
                        ms = page.evaluate(f"window.wnViewer.measure({a.frames}, {{layout: '{layout}'}})")
                        r = dict(backend=backend, renderer=info, sampling=sampling, layout=layout, size=a.size,
                                 frames=a.frames, ms_per_frame=round(ms, 2), fps=round(1000 / ms, 1),
                                 first_read_s=round(compile_s, 1), timings=page.evaluate("window.wnViewer.state.timings"))
                        results.append(r)
                        print(json.dumps(r), flush=True)
                    page.close()
            b.close()
    finally:
        srv.kill()


if __name__ == "__main__":
    main()
