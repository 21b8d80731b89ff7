// WebGL2 backend: the GLSL ES export of `wangnoise shader --lang glsl-es` with the viewer's
// fragment code after it, the two chains as R32F textures (every level, read with texelFetch:
// no float filtering extension needed).

import { glslMain, GLSL_PRELUDE, GLSL_VERTEX } from "./shader-src.js";
import { levelOffsets } from "./wasm.js";

const UNIFORMS = ["u_wang", "u_periodic", "wn_tables", "u_centre", "u_panel", "u_range", "u_scale", "u_split", "u_height",
  "u_edges", "u_raw", "u_levels"];

export class Gl2Backend {
  static create(canvas) {
    const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true });
    if (!gl) {
      throw new Error("this browser has no WebGL2");
    }
    return new Gl2Backend(canvas, gl);
  }

  constructor(canvas, gl) {
    this.name = "webgl2";
    this.canvas = canvas;
    this.gl = gl;
    this.floatTargets = !!gl.getExtension("EXT_color_buffer_float");
    this.programs = [null, null];
    this.textures = [];
    const dbg = gl.getExtension("WEBGL_debug_renderer_info");
    this.renderer = dbg ? gl.getParameter(dbg.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER);
  }

  compile(type, src) {
    const gl = this.gl;
    const s = gl.createShader(type);
    gl.shaderSource(s, src);
    gl.compileShader(s);
    return s;
  }

  // Takes the include of a new map and links its nearest-texel program now; the filtered one
  // (the chain sampler) when first asked for. Chromium defers the driver's real compile to the
  // first draw, so `prepare` draws once and waits.
  setShader(include) {
    for (const p of this.programs) {
      if (p) this.gl.deleteProgram(p.program);
    }
    this.include = include;
    this.programs = [null, null];
    this.link(0);
  }

  link(mode) {
    const gl = this.gl;
    const vs = this.compile(gl.VERTEX_SHADER, GLSL_VERTEX);
    const fs = this.compile(gl.FRAGMENT_SHADER, GLSL_PRELUDE + this.include + glslMain(mode === 1));
    const p = gl.createProgram();
    gl.attachShader(p, vs);
    gl.attachShader(p, fs);
    gl.linkProgram(p);
    if (!gl.getProgramParameter(p, gl.LINK_STATUS)) {
      const log = gl.getShaderInfoLog(fs) || gl.getProgramInfoLog(p);
      throw new Error(`GLSL ES program: ${log}`);
    }
    const loc = Object.fromEntries(UNIFORMS.map((u) => [u, gl.getUniformLocation(p, u)]));
    // Texture units, fixed: float samplers and the table's integer sampler must never share one.
    gl.useProgram(p);
    gl.uniform1i(loc.u_wang, 0);
    gl.uniform1i(loc.u_periodic, 1);
    gl.uniform1i(loc.wn_tables, 2);
    this.programs[mode] = { program: p, loc };
    return this.programs[mode];
  }

  ready(mode) {
    return this.programs[mode] !== null;
  }

  // Links the program of `mode` and makes the driver compile it (one small draw, waited for).
  async prepare(mode) {
    if (this.ready(mode)) return;
    const prog = this.link(mode);
    const gl = this.gl;
    const fb = gl.createFramebuffer();
    const tex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.RGBA8, 1, 1);
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
    gl.viewport(0, 0, 1, 1);
    gl.useProgram(prog.program);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4));
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.deleteFramebuffer(fb);
    gl.deleteTexture(tex);
  }

  upload(side, levels, chain) {
    const gl = this.gl;
    const tex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    gl.texStorage2D(gl.TEXTURE_2D, levels, gl.R32F, side, side);
    for (const [l, { offset, side: s }] of levelOffsets(side, levels).entries()) {
      gl.texSubImage2D(gl.TEXTURE_2D, l, 0, 0, s, s, gl.RED, gl.FLOAT, chain.subarray(offset, offset + s * s));
    }
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST_MIPMAP_NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAX_LEVEL, levels - 1);
    return tex;
  }

  // The table texture the include reads (`uniform highp usampler2D wn_tables`: R32UI,
  // `width` texels a row), on texture unit 2.
  setTables(texels, width, rows) {
    const gl = this.gl;
    if (this.tables) {
      gl.deleteTexture(this.tables);
    }
    this.tables = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, this.tables);
    gl.pixelStorei(gl.UNPACK_ALIGNMENT, 4);
    gl.texStorage2D(gl.TEXTURE_2D, 1, gl.R32UI, width, rows);
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, width, rows, gl.RED_INTEGER, gl.UNSIGNED_INT, texels);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
  }

  setMaps(maps) {
    const gl = this.gl;
    for (const t of this.textures) {
      gl.deleteTexture(t);
    }
    const { side, levels } = maps.info;
    this.levels = levels;
    this.textures = [this.upload(side, levels, maps.wang), this.upload(side, levels, maps.periodic)];
  }

  draw(v, width, height) {
    const gl = this.gl;
    const prog = this.programs[v.mode] || this.link(v.mode);
    const u = prog.loc;
    gl.viewport(0, 0, width, height);
    gl.useProgram(prog.program);
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D, this.textures[0]);
    gl.activeTexture(gl.TEXTURE1);
    gl.bindTexture(gl.TEXTURE_2D, this.textures[1]);
    gl.activeTexture(gl.TEXTURE2);
    gl.bindTexture(gl.TEXTURE_2D, this.tables);
    gl.uniform2f(u.u_centre, v.centre[0], v.centre[1]);
    gl.uniform2f(u.u_panel, v.panel[0], v.panel[1]);
    gl.uniform2f(u.u_range, v.range[0], v.range[1]);
    gl.uniform1f(u.u_scale, v.scale);
    gl.uniform1f(u.u_split, v.split);
    gl.uniform1f(u.u_height, height);
    gl.uniform1i(u.u_edges, v.edges ? 1 : 0);
    gl.uniform1i(u.u_raw, v.raw ? 1 : 0);
    gl.uniform1i(u.u_levels, this.levels);
    gl.drawArrays(gl.TRIANGLES, 0, 3);
  }

  // One frame to the canvas.
  frame(v) {
    const gl = this.gl;
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    this.draw(v, this.canvas.width, this.canvas.height);
  }

  // Waits until the GPU has finished everything submitted (a one-pixel read back).
  async finish() {
    const gl = this.gl;
    const px = new Uint8Array(4);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
  }

  // Renders `v` offscreen at width x height and reads it back, rows from the top: raw floats
  // (one a pixel) or RGBA bytes.
  async read(v, width, height) {
    const gl = this.gl;
    if (v.raw && !this.floatTargets) {
      throw new Error("WebGL2 without EXT_color_buffer_float cannot render floats");
    }
    const tex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.texStorage2D(gl.TEXTURE_2D, 1, v.raw ? gl.RGBA32F : gl.RGBA8, width, height);
    const fb = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
    this.draw(v, width, height);
    const out = v.raw ? new Float32Array(width * height * 4) : new Uint8Array(width * height * 4);
    gl.readPixels(0, 0, width, height, gl.RGBA, v.raw ? gl.FLOAT : gl.UNSIGNED_BYTE, out);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.deleteFramebuffer(fb);
    gl.deleteTexture(tex);
    return flipRows(out, width, height, v.raw);
  }
}

// WebGL reads rows from the bottom; the viewer's rows grow downward. Raw reads keep the red
// channel only.
function flipRows(data, width, height, raw) {
  const per = raw ? 1 : 4;
  const out = raw ? new Float32Array(width * height) : new Uint8Array(width * height * 4);
  for (let y = 0; y < height; y++) {
    const src = (height - 1 - y) * width * 4;
    for (let x = 0; x < width; x++) {
      for (let c = 0; c < per; c++) {
        out[(y * width + x) * per + c] = data[src + x * 4 + c];
      }
    }
  }
  return out;
}
