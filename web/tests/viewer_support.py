"""Fixtures of the viewer's browser tests: the page served by `wangnoise view`, headless
Chromium (the system's, driven by Playwright; never a downloaded browser), and the CLI for the
native references.

Run from the repository root: target/pyenv/bin/python -m pytest -q web/tests
(scripts/test.sh builds the bundle with ./scripts/build-web.sh and installs chromium and
playwright first). Nothing is skipped: a missing piece fails the tests with what to do."""

import json
import os
import re
import shutil
import subprocess
from pathlib import Path
from urllib.parse import urlencode

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
WEB = ROOT / "web"
BIN = Path(os.environ.get("WANGNOISE_BIN", ROOT / "target" / "release" / "wangnoise"))

# Headless Chromium with WebGL2 on SwiftShader and WebGPU on its fallback adapter.
CHROMIUM_ARGS = [
    "--headless=new",
    "--no-sandbox",
    "--enable-unsafe-webgpu",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--enable-features=Vulkan",
]

BACKENDS = ["webgl2", "webgpu"]

# The viewer's defaults of the controls a config may leave out (those of `wangnoise generate`).
BASE = dict(fractal="none", octaves=4, lacunarity=2, gain=0.5, band=None, mapping="pcg", mapping_seed=None)


def cli(*args, cwd=None):
    """Runs the CLI; returns its standard output (fails the test with its error otherwise)."""
    if not BIN.is_file():
        pytest.fail(f"{BIN} is missing: cargo build --release -p wangnoise-cli (or set WANGNOISE_BIN)")
    p = subprocess.run([str(BIN), *map(str, args)], capture_output=True, text=True, cwd=cwd)
    if p.returncode != 0:
        pytest.fail(f"wangnoise {' '.join(map(str, args))}: {p.stderr}")
    return p.stdout


@pytest.fixture(scope="session")
def server():
    """`wangnoise view` serving web/ on a free port."""
    if not (WEB / "pkg" / "wangnoise_web.wasm").is_file():
        pytest.fail("web/pkg/wangnoise_web.wasm is missing: run ./scripts/build-web.sh")
    p = subprocess.Popen(
        [str(BIN), "view", "--port", "0", "--no-open", "--dir", str(WEB)], stdout=subprocess.PIPE, text=True
    )
    line = p.stdout.readline()
    m = re.search(r"http://127\.0\.0\.1:\d+/", line)
    if not m:
        p.kill()
        pytest.fail(f"wangnoise view printed no URL: {line!r}")
    yield m.group(0)
    p.kill()
    p.wait()


@pytest.fixture(scope="session")
def browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.fail("Python playwright is missing: pip install playwright (scripts/test.sh does)")
    exe = shutil.which("chromium")
    if not exe:
        pytest.fail("chromium is missing: apt-get install chromium (scripts/test.sh does)")
    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
        yield b
        b.close()


class Viewer:
    """One viewer page and its `window.wnViewer` face."""

    def __init__(self, page, backend):
        self.page = page
        self.backend = backend

    def set(self, **values):
        """Sets controls by id (noise parameters by their name) and rebuilds; returns the info."""
        return self.page.evaluate("(v) => window.wnViewer.set(v)", values)

    def configure(self, **config):
        """Sets a whole config: the controls it leaves out get their defaults (BASE)."""
        return self.set(**{**BASE, **config})

    def read(self, **view):
        """Renders offscreen and reads back: raw floats (raw=True, one a pixel) or RGBA bytes,
        rows from the top, as a (height, width) or (height, width, 4) array."""
        w, h = view["width"], view["height"]
        data = self.page.evaluate("(v) => window.wnViewer.read(v)", view)
        if view.get("raw"):
            return np.array(data, dtype=np.float32).reshape(h, w)
        return np.array(data, dtype=np.uint8).reshape(h, w, 4)

    def request(self):
        return self.page.evaluate("window.wnViewer.request()")

    def maps(self, request):
        m = self.page.evaluate("(r) => window.wnViewer.mapFloats(r)", request)
        return m["info"], np.array(m["wang"], dtype=np.float32), np.array(m["periodic"], dtype=np.float32)

    def shaders(self, request):
        return self.page.evaluate("(r) => window.wnViewer.shaders(r)", request)

    def status(self):
        return self.page.inner_text("#status")


@pytest.fixture
def open_viewer(browser, server):
    """Opens the viewer with a backend and query settings; waits until its first frame is drawn."""
    pages = []

    def open_(backend, **query):
        q = {"backend": backend, "continuous": "0", "size": "256x128", "sampling": "nearest", **query}
        q = {k: val for k, val in q.items() if val is not None}  # None: leave the page's default
        if backend == "webgpu":
            # Headless Chromium cannot present a WebGPU canvas: render offscreen.
            q["offscreen"] = "1"
        page = browser.new_page()
        page.set_default_timeout(300_000)
        pages.append(page)
        page.goto(server + "index.html?" + urlencode(q))
        page.evaluate("window.wnViewer.ready")
        assert page.evaluate("window.wnViewer.state.backend.name") == backend
        assert page.evaluate("window.wnViewer.state.frames") >= 1
        return Viewer(page, backend)

    yield open_
    for p in pages:
        p.close()


def cli_flags(config):
    """The `wangnoise generate` flags of a viewer config (control ids as keys)."""
    names = {"colors": "colors"}
    skip = {"noise", "mapping", "mapping_seed"}
    flags = []
    fractal = config.get("fractal", "none") != "none"
    for k, v in config.items():
        if k in skip or v is None or (not fractal and k in ("fractal", "octaves", "lacunarity", "gain")):
            continue
        flag = "--" + names.get(k, k).replace("_", "-")
        if k == "output":
            flag = "--worley-output"
        flags += [flag, str(v).lower() if isinstance(v, bool) else str(v)]
    return flags


def native_map(tmp_path, config, name="map"):
    """`wangnoise generate` of the same parameters: (the float map, its sidecar path)."""
    out = tmp_path / f"{name}.npy"
    cli("generate", config["noise"], *cli_flags(config), "-o", out)
    return np.load(out), out.with_suffix(".json")


def box_reduce(a):
    """The core's 2x2 box reduction, in the same float32 operations: ((a + b) + (c + d)) / 4."""
    return ((a[0::2, 0::2] + a[0::2, 1::2]) + (a[1::2, 0::2] + a[1::2, 1::2])) * np.float32(0.25)


def chain_levels(flat, side, levels):
    out, at = [], 0
    for l in range(levels):
        s = side >> l
        out.append(flat[at : at + s * s].reshape(s, s))
        at += s * s
    assert at == flat.size
    return out


def sidecar(path):
    return json.loads(Path(path).read_text())
