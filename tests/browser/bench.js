// The browser benchmark (scripts/browser_bench.py at full size; tests/browser/test_bench.py small):
// in one WebGL2 context, side by side, our specialised direct Perlin (permutation table, and the
// table-free perlin-hash) against glsl-noise's classic
// 2D Perlin (Stefan Gustavson's `cnoise`, from npm), Gabor and Worley, a plain texture read, and
// the Wang sampler against texture()/textureGrad() on the same texture at 1 and 16 reads a
// pixel; each program's first draw (WebGL2 compiles there) and its median frame. Then the
// WebGPU pipelines of the WGSL exports (createRenderPipelineAsync).
import * as g from '/glue.js';

const SCALE = 0.75; // plane pixels a fragment (as crates/wangnoise-gpu's gpu_bench)

const fragment = (include, body) => `${g.GLSL_ES_HEADER}${include}
uniform highp sampler2D wangMap;
uniform vec2 origin;
out vec4 outColor;
void main() {
  vec2 planePx = origin + gl_FragCoord.xy * ${SCALE.toFixed(2)};
  vec2 uv = planePx / float(WN_MAP_SIDE);
  vec2 dx = dFdx(uv);
  vec2 dy = dFdy(uv);
  ${body}
}`;

// `n` reads a pixel: one at uv, or a 4x4 grid of taps 3 map texels apart from it (a filter's
// neighbourhood), after `setup`.
const reads = (n, read, setup = '') =>
  n === 1
    ? `outColor = ${read('uv')};`
    : `vec4 acc = vec4(0.0);${setup}
  for (int i = 0; i < ${n}; i++) {
    vec2 o = vec2(float(i & 3), float(i >> 2)) * (3.0 / float(WN_MAP_SIDE));
    acc += ${read('uv + o')};
  }
  outColor = acc;`;

export async function runBench({ width, height, runs, only = [] }) {
  const [perlin, perlinHash, olano, gabor, worley, peer, map, tables] = await Promise.all([
    g.fetchText('/bench/perlin.glsl'),
    g.fetchText('/bench/perlin-hash.glsl'),
    g.fetchText('/bench/olano.glsl'),
    g.fetchText('/bench/gabor.glsl'),
    g.fetchText('/bench/worley.glsl'),
    g.fetchText('/node_modules/glsl-noise/classic/2d.glsl'),
    g.fetchNpy('/maps/perlin.npy'),
    g.fetchNpy('/tables.npy'),
  ]);
  // glslify's export pragma is not GLSL.
  const peerSrc = peer.replace(/#pragma glslify.*$/m, '') + '\nconst uint WN_MAP_SIDE = 512u;\n';
  const cases = [
    ['direct Perlin, ours (specialised)', perlin, 'outColor = vec4(wn_noise(planePx));'],
    ['direct perlin-hash (arithmetic hash, nothing bound), ours', perlinHash, 'outColor = vec4(wn_noise(planePx));'],
    ['direct Perlin, glsl-noise cnoise', peerSrc, 'outColor = vec4(cnoise(planePx / 16.0));'],
    ['direct Olano (arithmetic hash), ours', olano, 'outColor = vec4(wn_noise(planePx));'],
    ['direct Gabor, ours', gabor, 'outColor = vec4(wn_noise(planePx));'],
    ['direct Worley, ours', worley, 'outColor = vec4(wn_noise(planePx));'],
    ['texture(), 1 read', perlin, reads(1, (uv) => `texture(wangMap, ${uv})`)],
    ['textureGrad(), 1 read', perlin, reads(1, (uv) => `textureGrad(wangMap, ${uv}, dx, dy)`)],
    ['Wang sampler wn_texture_grad, 1 read', perlin, reads(1, (uv) => `wn_texture_grad(wangMap, ${uv}, dx, dy)`)],
    ['textureGrad(), 16 reads', perlin, reads(16, (uv) => `textureGrad(wangMap, ${uv}, dx, dy)`)],
    ['Wang sampler wn_texture_grad, 16 reads', perlin, reads(16, (uv) => `wn_texture_grad(wangMap, ${uv}, dx, dy)`)],
    ['Wang sampler through one tile block, 16 reads', perlin,
      reads(16, (uv) => `wn_texture_grad_block(wangMap, block, ${uv}, dx, dy)`, '\n  WnTileBlock block = wn_tile_block(uv);')],
  ];
  // `only`: names containing one of these strings (all when empty).
  const chosen = only.length ? cases.filter(([name]) => only.some((o) => name.includes(o))) : cases;
  const ctx = g.webgl2(width, height);
  const linear = g.textures(ctx.gl, map, tables, { linear: true }).linear;
  // Olano's include reads its own gradient table (the other noises' tables are the perlin ones
  // or none): bound on unit 2 for its program.
  const olanoTables = await g.fetchNpy('/bench/olano_tables.npy');
  // Compile each program (its first draw, one pixel), then time every program once a round,
  // `runs` rounds: load from other processes only adds time, so the minimum over the rounds
  // is the steadiest figure; the median is kept too.
  const programs = chosen.map(([name, include, body]) => {
    const p = g.program(ctx.gl, g.FULLSCREEN_VS, fragment(include, body));
    const bind = () => {
      g.use(ctx.gl, p, { origin: [-3000, 1700] });
      if (include === olano) g.bindTables(ctx.gl, p, olanoTables, 2);
    };
    bind();
    const compile = g.timeDraws(ctx, 0).first;
    return { name, bind, compile, frames: [] };
  });
  for (let round = 0; round < runs; round++) {
    for (const p of programs) {
      p.bind();
      p.frames.push(g.timeFrame(ctx));
    }
  }
  const results = programs.map(({ name, compile, frames }) => {
    frames.sort((a, b) => a - b);
    const frame = frames[0];
    return { name, api: 'WebGL2', first: compile, frame, median: frames[Math.floor(frames.length / 2)],
      nsPerPixel: (frame * 1e6) / (width * height) };
  });
  // A value of each program, drawn once more (finite: the test checks).
  for (const [i, p] of programs.entries()) {
    p.bind();
    ctx.gl.drawArrays(ctx.gl.TRIANGLES, 0, 3);
    const px = new Float32Array(4);
    ctx.gl.readPixels(width >> 1, height >> 1, 1, 1, ctx.gl.RGBA, ctx.gl.FLOAT, px);
    results[i].sample = px[0];
  }
  return { width, height, runs, linear, results, webgpu: await webgpuCompiles(), renderer: rendererName(ctx.gl) };
}

function rendererName(gl) {
  const ext = gl.getExtension('WEBGL_debug_renderer_info');
  return ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
}

// createRenderPipelineAsync of each WGSL export with a direct-evaluation fragment.
async function webgpuCompiles() {
  const adapter = navigator.gpu && (await navigator.gpu.requestAdapter());
  if (!adapter) return [];
  const device = await adapter.requestDevice();
  const out = [];
  for (const noise of ['perlin', 'gabor', 'worley']) {
    const include = await g.fetchText(`/bench/${noise}.wgsl`);
    const code = `${include}
@vertex fn wn_bench_vs(@builtin(vertex_index) i: u32) -> @builtin(position) vec4<f32> {
    let p = vec2<f32>(f32((i << 1u) & 2u), f32(i & 2u));
    return vec4<f32>(p * 2.0 - 1.0, 0.0, 1.0);
}
@fragment fn wn_bench_fs(@builtin(position) pos: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(wn_noise(pos.xy));
}`;
    const t = performance.now();
    const module = device.createShaderModule({ code });
    await device.createRenderPipelineAsync({
      layout: 'auto',
      vertex: { module, entryPoint: 'wn_bench_vs' },
      fragment: { module, entryPoint: 'wn_bench_fs', targets: [{ format: 'rgba32float' }] },
    });
    out.push({ name: `WGSL export, ${noise} direct`, api: 'WebGPU', pipeline: performance.now() - t });
  }
  return out;
}
