// Page glue of the browser tests and the benchmark (not part of any snippet): files, raw
// WebGL2 programs and textures, read-back and timing.

// A .npy file (2D, float32 or uint32, C order) as { data, height, width }.
export function readNpy(buffer) {
  const headerLength = new DataView(buffer).getUint16(8, true);
  const header = new TextDecoder().decode(new Uint8Array(buffer, 10, headerLength));
  const [height, width] = header.match(/\((\d+), (\d+)\)/).slice(1).map(Number);
  const Type = header.includes("'<u4'") ? Uint32Array : Float32Array;
  return { data: new Type(buffer, 10 + headerLength, height * width), height, width };
}

export async function fetchNpy(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: ${r.status}`);
  return readNpy(await r.arrayBuffer());
}

export async function fetchText(url) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`${url}: ${r.status}`);
  return r.text();
}

// Base64 of a typed array's bytes (how pixels travel back to Python).
export function toBase64(array) {
  const bytes = new Uint8Array(array.buffer, array.byteOffset, array.byteLength);
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s);
}

// Channel `c` of RGBA pixels.
export function channel(rgba, c) {
  const out = new Float32Array(rgba.length / 4);
  for (let i = 0; i < out.length; i++) out[i] = rgba[4 * i + c];
  return out;
}

export const FULLSCREEN_VS = `#version 300 es
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
  gl_Position = vec4(p * 2.0 - 1.0, 0.0, 1.0);
}`;

export const GLSL_ES_HEADER = '#version 300 es\nprecision highp float;\nprecision highp int;\n';

// A WebGL2 context drawing into a width x height RGBA32F framebuffer.
export function webgl2(width, height) {
  const canvas = document.createElement('canvas');
  canvas.width = width;
  canvas.height = height;
  const gl = canvas.getContext('webgl2', { antialias: false });
  if (!gl) throw new Error('no WebGL2');
  if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('no EXT_color_buffer_float');
  const target = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, target);
  gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA32F, width, height);
  const fb = gl.createFramebuffer();
  gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
  gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, target, 0);
  gl.viewport(0, 0, width, height);
  return { gl, width, height };
}

// Compiles and links; the driver's real compile happens at the first draw (time that).
export function program(gl, vs, fs) {
  const shader = (type, src) => {
    const s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    if (!gl.getShaderParameter(s, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(s));
    return s;
  };
  const p = gl.createProgram();
  gl.attachShader(p, shader(gl.VERTEX_SHADER, vs));
  gl.attachShader(p, shader(gl.FRAGMENT_SHADER, fs));
  gl.linkProgram(p);
  if (!gl.getProgramParameter(p, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(p));
  return p;
}

// The map (R32F, REPEAT, nearest or linear with mips) on unit 0, the tables (R32UI) on unit 1.
export function textures(gl, map, tables, { linear = false } = {}) {
  gl.activeTexture(gl.TEXTURE0);
  const m = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, m);
  gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.R32F, map.width, map.height, 0, gl.RED, gl.FLOAT, map.data);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.REPEAT);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.REPEAT);
  const canLinear = linear && gl.getExtension('OES_texture_float_linear');
  if (canLinear) gl.generateMipmap(gl.TEXTURE_2D);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, canLinear ? gl.LINEAR_MIPMAP_LINEAR : gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, canLinear ? gl.LINEAR : gl.NEAREST);
  gl.activeTexture(gl.TEXTURE1);
  const t = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, t);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.R32UI, tables.width, tables.height, 0, gl.RED_INTEGER, gl.UNSIGNED_INT, tables.data);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  return { linear: !!canLinear };
}

// Uploads another table texture on `unit` and points `p`'s wn_tables at it.
export function bindTables(gl, p, tables, unit) {
  gl.activeTexture(gl.TEXTURE0 + unit);
  const t = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, t);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.R32UI, tables.width, tables.height, 0, gl.RED_INTEGER, gl.UNSIGNED_INT, tables.data);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  gl.uniform1i(gl.getUniformLocation(p, 'wn_tables'), unit);
}

// Binds the textures' units and the given float uniforms of `p`.
export function use(gl, p, uniforms = {}) {
  gl.useProgram(p);
  const set = (name, f) => {
    const at = gl.getUniformLocation(p, name);
    if (at !== null) f(at);
  };
  set('wangMap', (at) => gl.uniform1i(at, 0));
  set('wn_tables', (at) => gl.uniform1i(at, 1));
  for (const [name, v] of Object.entries(uniforms)) {
    set(name, (at) => (Array.isArray(v) ? gl[`uniform${v.length}fv`](at, v) : gl.uniform1f(at, v)));
  }
}

// Draws once and reads the framebuffer back (rows bottom-up).
export function drawAndRead({ gl, width, height }) {
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  const px = new Float32Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.FLOAT, px);
  return px;
}

// Milliseconds of one draw, waited for by a one-pixel read.
export function timeFrame({ gl }) {
  const one = new Float32Array(4);
  const t = performance.now();
  gl.drawArrays(gl.TRIANGLES, 0, 3);
  gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.FLOAT, one);
  return performance.now() - t;
}

// Milliseconds of the first draw, into a 1 x 1 viewport (the driver's compile, WebGL2 compiles
// at the first draw), then the median frame over `runs` draws, each waited for by a one-pixel
// read.
export function timeDraws(ctx, runs) {
  const { gl, width, height } = ctx;
  const frame = () => timeFrame(ctx);
  gl.viewport(0, 0, 1, 1);
  const first = frame();
  gl.viewport(0, 0, width, height);
  const times = [];
  for (let i = 0; i < runs; i++) times.push(frame());
  times.sort((a, b) => a - b);
  return { first, frame: times[Math.floor(times.length / 2)] };
}
