// WebGPU backend: the WGSL export of `wangnoise shader --lang wgsl` with the viewer's entry
// points after it, the two chains as r32float textures (every level, read with textureLoad).
// `offscreen`: render into a texture instead of the canvas (headless Chromium cannot present a
// WebGPU canvas); frames are then copied to the canvas through a 2D context.

import { WGSL_MAIN } from "./shader-src.js";
import { levelOffsets } from "./wasm.js";

const UNIFORM_BYTES = 48;

export class GpuBackend {
  static async create(canvas, offscreen) {
    if (!navigator.gpu) {
      throw new Error("this browser has no WebGPU (navigator.gpu)");
    }
    const adapter = await navigator.gpu.requestAdapter();
    if (!adapter) {
      throw new Error("WebGPU: no adapter");
    }
    const device = await adapter.requestDevice();
    return new GpuBackend(canvas, adapter, device, offscreen);
  }

  constructor(canvas, adapter, device, offscreen) {
    this.name = "webgpu";
    this.canvas = canvas;
    this.device = device;
    this.offscreen = offscreen;
    const info = adapter.info || {};
    this.renderer = [info.vendor, info.architecture, info.device, info.description].filter(Boolean).join(" ") || "WebGPU adapter";
    this.lost = null;
    device.lost.then((i) => { this.lost = i.message || i.reason; });
    this.uniforms = device.createBuffer({ size: UNIFORM_BYTES, usage: GPUBufferUsage.UNIFORM | GPUBufferUsage.COPY_DST });
    this.format = offscreen ? "rgba8unorm" : navigator.gpu.getPreferredCanvasFormat();
    if (offscreen) {
      this.ctx2d = canvas.getContext("2d");
    } else {
      this.context = canvas.getContext("webgpu");
      this.context.configure({ device, format: this.format, alphaMode: "opaque" });
    }
    this.pipelines = new Map();
    this.textures = [];
  }

  // Takes the include of a new map: builds the nearest-texel display pipeline now and the
  // filtered one (the chain sampler) in the background (createRenderPipelineAsync).
  async setShader(include) {
    const device = this.device;
    device.pushErrorScope("validation");
    const module = device.createShaderModule({ code: include + WGSL_MAIN });
    const info = await module.getCompilationInfo();
    const errors = info.messages.filter((m) => m.type === "error");
    const scope = await device.popErrorScope();
    if (errors.length || scope) {
      const text = errors.map((m) => `${m.lineNum}:${m.linePos} ${m.message}`).join("\n") || scope.message;
      throw new Error(`WGSL module: ${text}`);
    }
    this.module = module;
    this.layout = device.createBindGroupLayout({
      entries: [
        { binding: 0, visibility: GPUShaderStage.FRAGMENT, buffer: { type: "uniform" } },
        { binding: 1, visibility: GPUShaderStage.FRAGMENT, texture: { sampleType: "unfilterable-float" } },
        { binding: 2, visibility: GPUShaderStage.FRAGMENT, texture: { sampleType: "unfilterable-float" } },
      ],
    });
    // Group 1: the export's table texture (permutations, gradients, mapping tables).
    this.tablesLayout = device.createBindGroupLayout({
      entries: [{ binding: 0, visibility: GPUShaderStage.FRAGMENT, texture: { sampleType: "uint" } }],
    });
    this.pipelines = new Map();
    this.bindGroup = null;
    await this.pipeline(this.format, 0);
  }

  // The table texture the include reads (r32uint, `width` texels a row).
  setTables(texels, width, rows) {
    if (this.tables) {
      this.tables.destroy();
    }
    this.tables = this.device.createTexture({
      size: [width, rows],
      format: "r32uint",
      usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST,
    });
    this.device.queue.writeTexture({ texture: this.tables }, texels, { bytesPerRow: width * 4 }, [width, rows]);
    this.tablesGroup = this.device.createBindGroup({
      layout: this.tablesLayout,
      entries: [{ binding: 0, resource: this.tables.createView() }],
    });
  }

  // The pipeline for a target format and mode, built once (a promise while it builds).
  pipeline(format, mode) {
    const key = `${format}:${mode}`;
    if (!this.pipelines.has(key)) {
      const desc = {
        layout: this.device.createPipelineLayout({ bindGroupLayouts: [this.layout, this.tablesLayout] }),
        vertex: { module: this.module, entryPoint: "wn_view_vs" },
        fragment: { module: this.module, entryPoint: mode === 1 ? "wn_view_fs_filtered" : "wn_view_fs_nearest", targets: [{ format }] },
        primitive: { topology: "triangle-list" },
      };
      const entry = { done: null, promise: null };
      entry.promise = this.device.createRenderPipelineAsync(desc).then((p) => { entry.done = p; return p; });
      this.pipelines.set(key, entry);
    }
    return this.pipelines.get(key).promise;
  }

  ready(mode) {
    const e = this.pipelines.get(`${this.format}:${mode}`);
    return !!(e && e.done);
  }

  async prepare(mode) {
    await this.pipeline(this.format, mode);
  }

  upload(side, levels, chain) {
    const t = this.device.createTexture({
      size: [side, side],
      mipLevelCount: levels,
      format: "r32float",
      usage: GPUTextureUsage.TEXTURE_BINDING | GPUTextureUsage.COPY_DST,
    });
    for (const [l, { offset, side: s }] of levelOffsets(side, levels).entries()) {
      this.device.queue.writeTexture({ texture: t, mipLevel: l }, chain, { offset: offset * 4, bytesPerRow: s * 4 }, [s, s]);
    }
    return t;
  }

  setMaps(maps) {
    for (const t of this.textures) {
      t.destroy();
    }
    const { side, levels } = maps.info;
    this.levels = levels;
    this.textures = [this.upload(side, levels, maps.wang), this.upload(side, levels, maps.periodic)];
    this.bindGroup = null;
  }

  writeUniforms(v) {
    const b = new ArrayBuffer(UNIFORM_BYTES);
    const f = new Float32Array(b);
    const u = new Uint32Array(b);
    f.set([v.centre[0], v.centre[1], v.panel[0], v.panel[1], v.range[0], v.range[1], v.scale, v.split]);
    u.set([v.edges ? 1 : 0, v.raw ? 1 : 0, this.levels, 0], 8);
    this.device.queue.writeBuffer(this.uniforms, 0, b);
  }

  group() {
    if (!this.bindGroup) {
      this.bindGroup = this.device.createBindGroup({
        layout: this.layout,
        entries: [
          { binding: 0, resource: { buffer: this.uniforms } },
          { binding: 1, resource: this.textures[0].createView() },
          { binding: 2, resource: this.textures[1].createView() },
        ],
      });
    }
    return this.bindGroup;
  }

  async encode(v, view, format) {
    const pipeline = await this.pipeline(format, v.mode);
    this.writeUniforms(v);
    const enc = this.device.createCommandEncoder();
    const pass = enc.beginRenderPass({
      colorAttachments: [{ view, loadOp: "clear", storeOp: "store", clearValue: [0, 0, 0, 1] }],
    });
    pass.setPipeline(pipeline);
    pass.setBindGroup(0, this.group());
    pass.setBindGroup(1, this.tablesGroup);
    pass.draw(3);
    pass.end();
    return enc;
  }

  async frame(v) {
    if (this.lost) {
      throw new Error(`WebGPU device lost: ${this.lost}`);
    }
    if (!this.offscreen) {
      const enc = await this.encode(v, this.context.getCurrentTexture().createView(), this.format);
      this.device.queue.submit([enc.finish()]);
      return;
    }
    const { width, height } = this.canvas;
    const px = await this.read(v, width, height);
    this.ctx2d.putImageData(new ImageData(new Uint8ClampedArray(px.buffer), width, height), 0, 0);
  }

  // A display-format target of the canvas's size (timing offscreen frames without read back).
  measureTarget() {
    const { width, height } = this.canvas;
    if (!this.timed || this.timed.width !== width || this.timed.height !== height) {
      this.timed = this.device.createTexture({ size: [width, height], format: "rgba8unorm", usage: GPUTextureUsage.RENDER_ATTACHMENT });
    }
    return this.timed.createView();
  }

  async finish() {
    await this.device.queue.onSubmittedWorkDone();
  }

  // Renders `v` offscreen at width x height and reads it back, rows from the top: raw floats
  // (one a pixel, from an rgba32float target) or RGBA bytes.
  async read(v, width, height) {
    const format = v.raw ? "rgba32float" : "rgba8unorm";
    const texel = v.raw ? 16 : 4;
    const target = this.device.createTexture({
      size: [width, height],
      format,
      usage: GPUTextureUsage.RENDER_ATTACHMENT | GPUTextureUsage.COPY_SRC,
    });
    const row = Math.ceil((width * texel) / 256) * 256;
    const buf = this.device.createBuffer({ size: row * height, usage: GPUBufferUsage.COPY_DST | GPUBufferUsage.MAP_READ });
    const enc = await this.encode(v, target.createView(), format);
    enc.copyTextureToBuffer({ texture: target }, { buffer: buf, bytesPerRow: row }, [width, height]);
    this.device.queue.submit([enc.finish()]);
    await buf.mapAsync(GPUMapMode.READ);
    const bytes = new Uint8Array(buf.getMappedRange());
    let out;
    if (v.raw) {
      out = new Float32Array(width * height);
      for (let y = 0; y < height; y++) {
        const rowF = new Float32Array(bytes.buffer, y * row, width * 4);
        for (let x = 0; x < width; x++) {
          out[y * width + x] = rowF[x * 4];
        }
      }
    } else {
      out = new Uint8Array(width * height * 4);
      for (let y = 0; y < height; y++) {
        out.set(bytes.subarray(y * row, y * row + width * 4), y * width * 4);
      }
    }
    buf.unmap();
    buf.destroy();
    target.destroy();
    return out;
  }
}
