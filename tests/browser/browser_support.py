"""Fixtures of the browser tests: a site (the files docs/shaders.md's `sh test=setup` block makes,
made by running that block with the built CLI, plus three.js from target/node and the page glue
of this folder) served over http, and headless Chromium (apt's, driven by Playwright).

Nothing is skipped: without Chromium, Playwright, three.js or the CLI the tests fail with what to
install (scripts/test.sh installs all of it)."""

import functools
import http.server
import os
import pathlib
import re
import shutil
import subprocess
import threading

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
HERE = pathlib.Path(__file__).resolve().parent
DOC = ROOT / "docs" / "shaders.md"
NODE_MODULES = ROOT / "target" / "node" / "node_modules"
CHROMIUM_ARGS = [
    "--headless=new",
    "--no-sandbox",
    "--enable-unsafe-webgpu",
    "--enable-unsafe-swiftshader",
    "--use-angle=swiftshader",
    "--enable-features=Vulkan",
]


def snippets(doc=DOC):
    """Every fenced block of `doc` marked `test=TAG`, as {TAG: body}; a tag appears once."""
    out = {}
    lines = doc.read_text().splitlines()
    i = 0
    while i < len(lines):
        m = re.match(r"^```\w* test=([\w-]+)\s*$", lines[i])
        i += 1
        if not m:
            continue
        body = []
        while not lines[i].startswith("```"):
            body.append(lines[i])
            i += 1
        assert m.group(1) not in out, f"two blocks marked test={m.group(1)} in {doc}"
        out[m.group(1)] = "\n".join(body) + "\n"
    return out


def wangnoise_bin():
    path = pathlib.Path(os.environ.get("WANGNOISE_BIN", ROOT / "target" / "release" / "wangnoise"))
    if not path.exists():
        pytest.fail(f"{path} not found: build it (cargo build --release -p wangnoise-cli) or set WANGNOISE_BIN")
    return path


def run_setup(block, cwd):
    """Runs a `sh test=setup` block line by line in `cwd`, with `wangnoise` the built CLI."""
    bindir = cwd / ".bin"
    bindir.mkdir(exist_ok=True)
    link = bindir / "wangnoise"
    if not link.exists():
        link.symlink_to(wangnoise_bin())
    env = dict(os.environ, PATH=f"{bindir}{os.pathsep}{os.environ['PATH']}")
    for line in block.splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            r = subprocess.run(["bash", "-euo", "pipefail", "-c", line], cwd=cwd, env=env, capture_output=True, text=True)
            assert r.returncode == 0, f"`{line}` failed:\n{r.stdout}{r.stderr}"


def wangnoise(cwd, *args):
    r = subprocess.run([str(wangnoise_bin()), *map(str, args)], cwd=cwd, capture_output=True, text=True)
    assert r.returncode == 0, f"wangnoise {' '.join(map(str, args))} failed:\n{r.stdout}{r.stderr}"


@pytest.fixture(scope="session")
def site(tmp_path_factory):
    """The served folder: the setup block's files, /node_modules, the glue of tests/browser."""
    d = tmp_path_factory.mktemp("site")
    run_setup(snippets()["setup"], d)
    three = NODE_MODULES / "three" / "build" / "three.module.js"
    if not three.exists():
        pytest.fail(f"{three} not found: npm install --prefix target/node three (scripts/test.sh does)")
    (d / "node_modules").symlink_to(NODE_MODULES)
    for f in HERE.glob("*.js"):
        shutil.copy(f, d / f.name)
    (d / "favicon.ico").write_bytes(b"")  # browsers ask for it; a 404 would count as an error
    return d


class _Quiet(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass

    def end_headers(self):
        self.send_header("Cache-Control", "no-store")
        super().end_headers()


@pytest.fixture(scope="session")
def server(site):
    """Base URL of `site` served on a free local port."""
    httpd = http.server.ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(_Quiet, directory=str(site)))
    t = threading.Thread(target=httpd.serve_forever, daemon=True)
    t.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()


@pytest.fixture(scope="session")
def browser():
    exe = shutil.which("chromium")
    if exe is None:
        pytest.fail("chromium not found: apt-get install chromium (scripts/test.sh does)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.fail("playwright not found: pip install playwright (scripts/test.sh does; never `playwright install`)")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=exe, args=CHROMIUM_ARGS)
        yield b
        b.close()


@pytest.fixture
def page(browser):
    """A fresh page whose script errors and console errors fail the test."""
    pg = browser.new_page()
    errors = []
    pg.on("pageerror", lambda e: errors.append(f"page error: {e}"))
    pg.on("console", lambda m: errors.append(f"console {m.type}: {m.text}") if m.type == "error" else None)
    pg.errors = errors
    yield pg
    pg.close()
