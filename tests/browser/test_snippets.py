"""docs/shaders.md's engine snippets run as written in headless Chromium (SwiftShader): the
three.js block as the page's module, the GLSL ES block and the tile-block body in a raw WebGL2
page, the WGSL block in a WebGPU page. Pixels come back as float32 and are compared with `wangnoise plane`: nearest
sampling of the float map bit for bit, direct evaluation within 1e-5."""

import base64

import numpy as np
import pytest

from browser_support import snippets, wangnoise

SIDE = 512  # the map of the setup block: K = 2, 128-pixel tiles


def floats(b64, height, width):
    return np.frombuffer(base64.b64decode(b64), dtype="<f4").reshape(height, width)


def plane(site, origin_tile, tiles=4):
    """`wangnoise plane` of the setup block's map: `tiles` x `tiles` tiles from `origin_tile`."""
    name = f"plane_{origin_tile[0]}_{origin_tile[1]}_{tiles}.npy"
    if not (site / name).exists():
        wangnoise(site, "plane", "--from", "maps/perlin.json", "--tiles", f"{tiles}x{tiles}",
                  "--origin", f"{origin_tile[0]},{origin_tile[1]}", "-o", name)
    return np.load(site / name)


def open_page(page, server, body):
    (page.site / "page.html").write_text(body)
    page.goto(f"{server}/page.html")
    page.wait_for_function("window.wnDone === true || window.wnError !== undefined", timeout=300_000)
    err = page.evaluate("window.wnError")
    assert err is None and not page.errors, f"{err}\n" + "\n".join(page.errors)
    return page.evaluate("window.wnResult")


@pytest.fixture
def site_page(page, site):
    page.site = site
    return page


THREE_HARNESS = """
// ---- test harness, after the snippet (not part of it): float read-back of both materials ----
try {
  renderer.setAnimationLoop(null);
  uniforms.display.value.set(1, 0); // raw values
  uniforms.mapsAcross.value = 1.0;  // one plane pixel a fragment on the 512 x 512 canvas
  const target = new THREE.WebGLRenderTarget(512, 512, { type: THREE.FloatType });
  const result = {};
  for (const [name, m] of [['sampled', sampled], ['direct', direct]]) {
    quad.material = m;
    const t = performance.now();
    renderer.setRenderTarget(target);
    renderer.render(scene, camera);
    const px = new Float32Array(512 * 512 * 4);
    renderer.readRenderTargetPixels(target, 0, 0, 512, 512, px);
    result[name + '_ms'] = performance.now() - t;
    const r = new Float32Array(512 * 512);
    for (let i = 0; i < r.length; i++) r[i] = px[4 * i];
    let s = '';
    const bytes = new Uint8Array(r.buffer);
    for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    result[name] = btoa(s);
  }
  window.wnResult = result;
  window.wnDone = true;
} catch (e) {
  window.wnError = String(e.stack || e);
}
"""


def test_threejs_snippet_as_written(site_page, server, site):
    js = snippets()["threejs"]
    body = f"""<!doctype html><html><body>
<script type="importmap">{{"imports": {{"three": "/node_modules/three/build/three.module.js"}}}}</script>
<script type="module">
window.addEventListener('error', (e) => {{ window.wnError = String(e.message); }});
{js}
{THREE_HARNESS}
</script></body></html>"""
    r = open_page(site_page, server, body)
    want = plane(site, (0, 0))
    # WebGL rows come bottom-up.
    sampled = floats(r["sampled"], 512, 512)[::-1]
    direct = floats(r["direct"], 512, 512)[::-1]
    assert np.array_equal(sampled, want), f"map sampling differs at {np.argwhere(sampled != want)[:5]}"
    err = np.abs(direct - want).max()
    assert err <= 1e-5, f"direct evaluation differs by {err}"
    print(f"three.js: sampled {r['sampled_ms']:.0f} ms, direct {r['direct_ms']:.0f} ms (first frames, compile included)")


WEBGL2_PAGE = """<!doctype html><html><body><script type="module">
import * as g from '/glue.js';
try {
  const [include, map, tables] = await Promise.all([
    g.fetchText('/@INCLUDE@'), g.fetchNpy('/@MAP@'), g.fetchNpy('/@TABLES@')]);
  const ctx = g.webgl2(512, 512);
  const p = g.program(ctx.gl, g.FULLSCREEN_VS, g.GLSL_ES_HEADER + include + SNIPPET);
  g.textures(ctx.gl, map, tables);
  g.use(ctx.gl, p, { origin: ORIGIN, canvasHeight: 512 });
  const t = performance.now();
  const px = g.drawAndRead(ctx);
  window.wnResult = { ms: performance.now() - t, fromMap: g.toBase64(g.channel(px, 0)), direct: g.toBase64(g.channel(px, 1)) };
  window.wnDone = true;
} catch (e) { window.wnError = String(e.stack || e); }
</script></body></html>"""


def webgl2_page(origin, include="wangnoise.glsl", map_="maps/perlin.npy", tables="tables.npy", shader=None):
    page = WEBGL2_PAGE.replace("@INCLUDE@", include).replace("@MAP@", map_).replace("@TABLES@", tables)
    return page.replace("ORIGIN", repr(origin)).replace("SNIPPET", repr(shader or snippets()["glsl-es"]))


# The tile-block body of docs/shaders.md in a fragment shader (harness, not part of the
# snippet): `uv` from the fragment's plane pixel, the snippet's `sum` in red, and the same 16
# taps read one by one through the mapping in green.
BLOCK_HARNESS = """uniform highp sampler2D map; // texture unit 0: the map
uniform vec2 origin;
uniform float canvasHeight;
out vec4 outColor;
void main() {
    vec2 uv = (origin + vec2(gl_FragCoord.x, canvasHeight - gl_FragCoord.y)) / float(WN_MAP_SIDE);
BODY
    vec4 each = vec4(0.0);
    for (int i = 0; i < 16; i++) {
        vec2 tap = uv + vec2(float(i & 3), float(i >> 2)) * (3.0 / float(WN_MAP_SIDE));
        each += wn_texture_grad(map, tap, dFdx(uv), dFdy(uv));
    }
    outColor = vec4(sum.r, each.r, 0.0, 1.0);
}
"""


def test_tile_block_snippet_as_written(site_page, server, site):
    """The block's 16 taps equal the per-tap mapping bit for bit, and, with nearest sampling of
    the float map, the CPU plane's 16 pixels summed in the same order."""
    origin_tile = (2, -3)
    origin = [origin_tile[0] * 128.0, origin_tile[1] * 128.0]
    shader = BLOCK_HARNESS.replace("BODY", snippets()["glsl-es-body"])
    r = open_page(site_page, server, webgl2_page(origin, shader=shader))
    block = floats(r["fromMap"], 512, 512)[::-1]
    each = floats(r["direct"], 512, 512)[::-1]
    assert np.array_equal(block, each), f"block and per-tap reads differ at {np.argwhere(block != each)[:5]}"
    # Taps reach 9 pixels right of and below the canvas: 5 x 5 tiles of the plane.
    p = plane(site, origin_tile, tiles=5)
    want = np.zeros((512, 512), np.float32)
    for i in range(16):
        dx, dy = 3 * (i & 3), 3 * (i >> 2)
        want = want + p[dy:dy + 512, dx:dx + 512]
    assert np.array_equal(block, want), f"block reads differ from the CPU plane at {np.argwhere(block != want)[:5]}"
    print(f"tile block: first frame {r['ms']:.0f} ms")


def test_webgl2_snippet_as_written(site_page, server, site):
    origin_tile = (-5, 2)
    origin = [origin_tile[0] * 128.0, origin_tile[1] * 128.0]
    body = webgl2_page(origin)
    r = open_page(site_page, server, body)
    want = plane(site, origin_tile)
    from_map = floats(r["fromMap"], 512, 512)[::-1]
    direct = floats(r["direct"], 512, 512)[::-1]
    assert np.array_equal(from_map, want), f"map sampling differs at {np.argwhere(from_map != want)[:5]}"
    err = np.abs(direct - want).max()
    assert err <= 1e-5, f"direct evaluation differs by {err}"
    print(f"WebGL2: first frame {r['ms']:.0f} ms")


@pytest.mark.parametrize("noise", ["gabor", "perlin-hash"])
def test_direct_evaluation_within_1e5_in_chromium(site_page, server, site, noise):
    """Gabor: SwiftShader's cos errs 1.9e-4 at Gabor's arguments; the library's own wn_cos (the
    CPU's cos_f32) keeps direct evaluation within 1e-5 of the CPU. perlin-hash: the table-free
    hash and gradients (nothing bound but the map this page draws beside them)."""
    d = site / noise
    d.mkdir(exist_ok=True)
    wangnoise(site, "generate", noise, "--tile-size", "64", "-o", f"{noise}/map.npy")
    wangnoise(site, "shader", "--lang", "glsl-es", "--from", f"{noise}/map.json", "-o", f"{noise}/wangnoise.glsl",
              "--tables-out", f"{noise}/tables.npy")
    wangnoise(site, "plane", "--from", f"{noise}/map.json", "--tiles", "8x8", "--origin", "-3,5",
              "-o", f"{noise}/plane.npy")
    body = webgl2_page([-192.0, 320.0], f"{noise}/wangnoise.glsl", f"{noise}/map.npy", f"{noise}/tables.npy")
    r = open_page(site_page, server, body)
    want = np.load(d / "plane.npy")
    err = np.abs(floats(r["direct"], 512, 512)[::-1] - want).max()
    print(f"{noise} in Chromium: max |GPU - CPU| = {err:.2e}")
    assert err <= 1e-5, f"{noise} direct evaluation differs by {err}"


WEBGPU_PAGE = """<!doctype html><html><body><script type="module">
import * as g from '/glue.js';
try {
  const [include, map] = await Promise.all([g.fetchText('/wangnoise.wgsl'), g.fetchNpy('/maps/perlin.npy')]);
  const adapter = await navigator.gpu.requestAdapter();
  if (!adapter) throw new Error('no WebGPU adapter');
  const device = await adapter.requestDevice();
  // The mesh: a full-screen triangle whose uv covers UV_SPAN from UV0 (one plane pixel a fragment).
  const vertex = `
struct WnTestVs { @builtin(position) pos: vec4<f32>, @location(2) uv: vec2<f32> }
@vertex fn wn_test_vs(@builtin(vertex_index) i: u32) -> WnTestVs {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    let uv = vec2<f32>(UV0) + p * UV_SPAN;
    return WnTestVs(vec4<f32>(p.x * 2.0 - 1.0, 1.0 - p.y * 2.0, 0.0, 1.0), uv);
}`;
  const code = include + '\\n' + SNIPPET + vertex;
  const module = device.createShaderModule({ code });
  const info = await module.getCompilationInfo();
  const errs = info.messages.filter((m) => m.type === 'error');
  if (errs.length) throw new Error(errs.map((m) => `${m.lineNum}:${m.linePos} ${m.message}`).join('\\n'));
  const empty = device.createBindGroupLayout({ entries: [] });
  const layout = device.createBindGroupLayout({ entries: [
    { binding: 0, visibility: GPUShaderStage.FRAGMENT, texture: { sampleType: 'unfilterable-float' } },
    { binding: 1, visibility: GPUShaderStage.FRAGMENT, sampler: { type: 'non-filtering' } },
  ] });
  const t0 = performance.now();
  const pipeline = await device.createRenderPipelineAsync({
    layout: device.createPipelineLayout({ bindGroupLayouts: [empty, empty, layout] }),
    vertex: { module, entryPoint: 'wn_test_vs' },
    fragment: { module, entryPoint: 'fragment', targets: [{ format: 'rgba32float' }] },
  });
  const compileMs = performance.now() - t0;
  const tex = device.createTexture({ size: [map.width, map.height], format: 'r32float',
    usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST });
  device.queue.writeTexture({ texture: tex }, map.data, { bytesPerRow: map.width * 4 }, [map.width, map.height]);
  const sampler = device.createSampler({ addressModeU: 'repeat', addressModeV: 'repeat', magFilter: 'nearest', minFilter: 'nearest' });
  const bind = device.createBindGroup({ layout, entries: [
    { binding: 0, resource: tex.createView() }, { binding: 1, resource: sampler }] });
  const target = device.createTexture({ size: [512, 512], format: 'rgba32float',
    usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC });
  const read = device.createBuffer({ size: 512 * 512 * 16, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ });
  const enc = device.createCommandEncoder();
  const pass = enc.beginRenderPass({ colorAttachments: [{ view: target.createView(), loadOp: 'clear', storeOp: 'store', clearValue: [0, 0, 0, 0] }] });
  pass.setPipeline(pipeline);
  pass.setBindGroup(2, bind);
  pass.draw(3);
  pass.end();
  enc.copyTextureToBuffer({ texture: target }, { buffer: read, bytesPerRow: 512 * 16 }, [512, 512]);
  device.queue.submit([enc.finish()]);
  await read.mapAsync(GPUMapMode.READ);
  const px = new Float32Array(read.getMappedRange().slice(0));
  window.wnResult = { compileMs, color: g.toBase64(g.channel(px, 0)) };
  window.wnDone = true;
} catch (e) { window.wnError = String(e.stack || e); }
</script></body></html>"""


def test_wgsl_snippet_as_written_in_webgpu(site_page, server, site):
    wgsl = snippets()["wgsl"]
    origin_tile = (3, -7)
    # The snippet shows plane_uv = uv * 4.0 map widths: uv of plane pixel p is p / (4 * SIDE).
    uv0 = [origin_tile[0] * 128.0 / (4 * SIDE), origin_tile[1] * 128.0 / (4 * SIDE)]
    # p in [0, 1] covers the 512 x 512 canvas: 512 plane pixels, one a fragment.
    span = 512 / (4 * SIDE)
    body = (WEBGPU_PAGE.replace("SNIPPET", repr(wgsl)).replace("vec2<f32>(UV0)", f"vec2<f32>({uv0[0]!r}, {uv0[1]!r})")
            .replace("UV_SPAN", repr(span)))
    r = open_page(site_page, server, body)
    want = plane(site, origin_tile)
    # The snippet displays 0.5 + 0.5 v; inverted here (within one rounding, 6e-8).
    got = (floats(r["color"], 512, 512).astype(np.float64) - 0.5) * 2.0
    err = np.abs(got - want).max()
    assert err <= 1.2e-7, f"map sampling differs by {err}"
    print(f"WebGPU: pipeline {r['compileMs']:.0f} ms")
