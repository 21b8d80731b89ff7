"""The viewer as a person uses it: dragging pans, the wheel zooms about the pointer, the frame
time shows on screen while frames run, and the picture follows the view."""

import math

import numpy as np
import pytest

from viewer_support import BACKENDS


def centre_scale(page):
    v = page.evaluate("window.wnViewer.state.view")
    return v["centre"], v["scale"]


@pytest.mark.parametrize("backend", BACKENDS)
def test_drag_pans_and_the_wheel_zooms_about_the_pointer(open_viewer, backend):
    v = open_viewer(backend, size="256x128", layout="wang")
    page = v.page
    page.set_viewport_size({"width": 1200, "height": 900})
    box = page.locator("#view").bounding_box()
    assert (box["width"], box["height"]) == (256, 128), "the canvas is shown at its own size"
    (x0, y0), s0 = centre_scale(page)
    assert s0 == 1
    before = v.read(width=64, height=32, mode="nearest")
    # Drag 40 px right and 10 px down: the plane moves with the pointer.
    page.mouse.move(box["x"] + 100, box["y"] + 60)
    page.mouse.down()
    page.mouse.move(box["x"] + 120, box["y"] + 65)
    page.mouse.move(box["x"] + 140, box["y"] + 70)
    page.mouse.up()
    (x1, y1), _ = centre_scale(page)
    assert (x1, y1) == (x0 - 40, y0 - 10)
    assert "centre (" in page.inner_text("#where")
    assert not np.array_equal(v.read(width=64, height=32, mode="nearest"), before)
    # Zoom out about a pointer 50 px left of the centre: the plane point under it stays put.
    # (A wheel event's clientX/Y are whole pixels; the canvas may sit at a fractional offset.)
    px, py = math.floor(box["x"]) + 78, math.floor(box["y"]) + 64
    qx, qy = px - box["x"], py - box["y"]
    under = (x1 + (qx - 128), y1 + (qy - 64))
    page.mouse.move(px, py)
    page.mouse.wheel(0, 500)
    page.wait_for_function("window.wnViewer.state.view.scale > 1")
    (x2, y2), s2 = centre_scale(page)
    assert s2 == pytest.approx(2.0, rel=1e-9)
    assert (x2 + (qx - 128) * s2, y2 + (qy - 64) * s2) == pytest.approx(under)


def test_frame_time_shows_while_frames_run(open_viewer):
    v = open_viewer("webgl2", size="64x32", continuous="1")
    page = v.page
    page.wait_for_function("window.wnViewer.state.intervals.length >= 3", timeout=120_000)
    text = page.inner_text("#frame")
    assert text.startswith("frame ") and " ms (" in text and "fps" in text, text
    info = page.inner_text("#info")
    for needle in ("webgl2 on", "map 512 x 512", "8 levels", "Wang chain 1.33 MiB", "periodic chain 1.33 MiB",
                   "compile + first frame"):
        assert needle in info, (needle, info)
    frames = page.evaluate("window.wnViewer.state.frames")
    page.wait_for_function(f"window.wnViewer.state.frames > {frames}")


@pytest.mark.parametrize("backend", BACKENDS)
def test_software_renderers_start_with_nearest_texels(open_viewer, backend):
    # The default the page keeps for software renderers, where a filtered frame costs about 7x a
    # nearest one (docs/viewer.md, the paragraph before "Compile cost").
    v = open_viewer(backend, sampling=None, size="64x32")
    assert "SwiftShader" in v.page.inner_text("#info") or "swiftshader" in v.page.inner_text("#info")
    assert v.page.input_value("#sampling") == "nearest"


@pytest.mark.parametrize("backend", BACKENDS)
def test_the_filtered_program_links(open_viewer, backend):
    """The chain-sampler program is valid GLSL ES / WGSL for the include (ANGLE's translator and
    the linker for WebGL2, Dawn's pipeline creation for WebGPU); test_viewer.py draws it."""
    v = open_viewer(backend, size="64x32")
    v.configure(noise="perlin", cell_size=16, seed=1, colors=3, tile_size=32, mapping="md5")
    if backend == "webgl2":
        ok = v.page.evaluate("(() => { const b = window.wnViewer.state.backend; b.link(1); return b.ready(1); })()")
    else:
        ok = v.page.evaluate("(async () => { const b = window.wnViewer.state.backend; await b.prepare(1); return b.ready(1); })()")
    assert ok


def test_query_parameters_preset_the_controls(open_viewer):
    v = open_viewer("webgl2", size="64x32", noise="worley", cell_size="8", tile_size="64", metric="chebyshev",
                    points="3", colors="3", mapping="md5")
    r = v.request()
    assert (r["noise"]["kind"], r["noise"]["metric"], r["noise"]["points"]) == ("worley", "chebyshev", 3)
    assert (r["cell_size"], r["tile_size"], r["colors"], r["mapping"]) == (8, 64, 3, "md5")
