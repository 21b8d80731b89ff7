// The viewer: maps made in the page by the core compiled to WebAssembly, drawn by the shader
// library's Wang sampler (WebGPU with the WGSL export, WebGL2 with the GLSL ES export), beside
// the periodic texture of equal memory. docs/viewer.md describes it; web/tests/ drive it.

import { WangWasm } from "./wasm.js";
import { Gl2Backend } from "./gl2.js";
import { GpuBackend } from "./gpu.js";
import { noiseParams, readNoise } from "./controls.js";

const $ = (id) => document.getElementById(id);
const query = new URLSearchParams(location.search);

const state = {
  catalog: null,
  wasm: null,
  backend: null,
  info: null,
  request: null,
  view: { centre: [0, 0], scale: 1 },
  timings: {},
  frames: 0,
  intervals: [],
  busy: null,
  again: false,
  dirty: true,
  error: null,
};

function setStatus(text, error = false) {
  const s = $("status");
  s.textContent = text;
  s.classList.toggle("error", error);
}

// ---- the request, from the controls -------------------------------------------------------

function optionalNumber(id) {
  const v = $(id).value.trim();
  return v === "" ? null : Number(v);
}

function buildRequest() {
  const mode = $("fractal").value;
  const fractal = {
    mode,
    octaves: mode === "none" ? 1 : Number($("octaves").value),
    lacunarity: Number($("lacunarity").value),
    gain: Number($("gain").value),
  };
  return {
    noise: readNoise($("params"), $("noise").value, fractal),
    cell_size: Number($("cell_size").value),
    seed: Number($("seed").value),
    colors: Number($("colors").value),
    tile_size: Number($("tile_size").value),
    band: optionalNumber("band"),
    mapping: $("mapping").value.trim(),
    mapping_seed: optionalNumber("mapping_seed"),
  };
}

function showParams(kind) {
  noiseParams($("params"), state.catalog, kind, state.catalog.noises[kind]);
  for (const input of $("params").querySelectorAll("[data-param]")) {
    input.addEventListener("change", () => apply());
  }
}

// ---- the view ------------------------------------------------------------------------------

function layout(width, height, which = $("layout").value) {
  if (which === "wang") {
    return { split: width, panel: [width, height] };
  }
  const half = Math.floor(width / 2);
  return { split: half, panel: [half, height] };
}

function currentView(overrides = {}) {
  const c = $("view");
  const width = overrides.width || c.width;
  const height = overrides.height || c.height;
  const l = layout(width, height, overrides.layout);
  const v = {
    centre: state.view.centre,
    scale: state.view.scale,
    range: state.info ? state.info.range : [-1, 1],
    mode: $("sampling").value === "nearest" ? 0 : 1,
    edges: $("edges").checked,
    raw: false,
    ...l,
  };
  for (const [k, val] of Object.entries(overrides)) {
    if (k === "origin") continue;
    if (k === "mode") v.mode = val === "nearest" || val === 0 ? 0 : 1;
    else if (!["width", "height", "layout"].includes(k)) v[k] = val;
  }
  if (overrides.origin) {
    // Local pixel q shows plane point origin + q (at this scale: origin + q * scale).
    v.centre = [overrides.origin[0] + 0.5 * v.panel[0] * v.scale, overrides.origin[1] + 0.5 * v.panel[1] * v.scale];
  }
  return v;
}

function describeView() {
  const [x, y] = state.view.centre;
  $("where").textContent = `centre (${x.toFixed(1)}, ${y.toFixed(1)}) px, ${state.view.scale.toPrecision(3)} plane px per screen px`;
}

function resetView() {
  const c = $("view");
  const l = layout(c.width, c.height);
  state.view = { centre: [l.panel[0] / 2, l.panel[1] / 2], scale: 1 };
  state.dirty = true;
  describeView();
}

// Drag to pan, wheel to zoom about the pointer.
function bindPointer() {
  const c = $("view");
  let drag = null;
  const toCanvas = (e) => {
    const r = c.getBoundingClientRect();
    return [((e.clientX - r.left) * c.width) / r.width, ((e.clientY - r.top) * c.height) / r.height];
  };
  c.addEventListener("pointerdown", (e) => {
    drag = toCanvas(e);
    c.setPointerCapture(e.pointerId);
  });
  c.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const p = toCanvas(e);
    state.view.centre = [
      state.view.centre[0] - (p[0] - drag[0]) * state.view.scale,
      state.view.centre[1] - (p[1] - drag[1]) * state.view.scale,
    ];
    drag = p;
    state.dirty = true;
    describeView();
  });
  c.addEventListener("pointerup", () => { drag = null; });
  c.addEventListener("wheel", (e) => {
    e.preventDefault();
    const [fx, fy] = toCanvas(e);
    const l = layout(c.width, c.height);
    const qx = fx < l.split ? fx : fx - l.split;
    const dq = [qx - l.panel[0] / 2, fy - l.panel[1] / 2];
    const s0 = state.view.scale;
    const s1 = Math.min(4096, Math.max(1 / 32, s0 * Math.pow(2, e.deltaY * 0.002)));
    state.view.centre = [state.view.centre[0] + dq[0] * (s0 - s1), state.view.centre[1] + dq[1] * (s0 - s1)];
    state.view.scale = s1;
    state.dirty = true;
    describeView();
  }, { passive: false });
}

// ---- building: maps in wasm, the shader for the same parameters ---------------------------

async function build(request) {
  const t0 = performance.now();
  const maps = state.wasm.maps(request);
  const t1 = performance.now();
  const shaders = state.wasm.shaders(request);
  const t2 = performance.now();
  const b = state.backend;
  await b.setShader(b.name === "webgpu" ? shaders.wgsl : shaders.glslEs);
  b.setTables(shaders.tables, shaders.info.table_width, shaders.info.table_rows);
  b.setMaps(maps);
  await b.frame(frameView());
  await b.finish();
  const t3 = performance.now();
  state.info = maps.info;
  state.request = request;
  state.shaders = shaders;
  state.timings = { map_ms: t1 - t0, shader_export_ms: t2 - t1, compile_first_frame_ms: t3 - t2 };
  state.frames += 1;
  state.dirty = true;
}

function showInfo() {
  const i = state.info;
  const t = state.timings;
  const mib = (i.texture_bytes / 1048576).toFixed(2);
  $("info").textContent =
    `${state.backend.name} on ${state.backend.renderer} | map ${i.side} x ${i.side}, ${i.levels} levels, ` +
    `K = ${i.colors}, tiles ${i.tile_size} px, band ${i.band}, mapping ${i.mapping} (seed ${i.mapping_seed}) | ` +
    `memory: Wang chain ${mib} MiB, periodic chain ${mib} MiB | ` +
    `map ${t.map_ms.toFixed(0)} ms, shader export ${t.shader_export_ms.toFixed(0)} ms, ` +
    `compile + first frame ${t.compile_first_frame_ms.toFixed(0)} ms` +
    (t.filtered_compile_ms ? `, filtered program ${t.filtered_compile_ms.toFixed(0)} ms` : "");
}

// Applies the controls; a change made while building is applied after it.
async function apply() {
  if (state.busy) {
    state.again = true;
    return state.busy;
  }
  state.busy = (async () => {
    do {
      state.again = false;
      const request = buildRequest();
      setStatus("building...");
      try {
        await build(request);
        state.error = null;
        showInfo();
        setStatus("ready");
      } catch (e) {
        state.error = e.message;
        setStatus(e.message, true);
      }
    } while (state.again);
  })();
  try {
    await state.busy;
  } finally {
    state.busy = null;
  }
}

// ---- frames --------------------------------------------------------------------------------

const nextFrame = () => new Promise((r) => requestAnimationFrame(r));

// The view to draw now: a mode whose program is not compiled yet is compiled in the background
// (WebGPU) or after the next paint (WebGL2 compiles at a draw, blocking the page), and the
// nearest-texel program draws meanwhile.
function frameView() {
  const v = currentView();
  const b = state.backend;
  if (!b.ready(v.mode)) {
    if (!state.preparing) {
      state.preparing = true;
      const mode = v.mode;
      setStatus(`compiling the ${mode === 1 ? "filtered (mip chain)" : "nearest"} program; nearest texels meanwhile...`);
      (async () => {
        await nextFrame();
        await nextFrame();
        const t0 = performance.now();
        try {
          await b.prepare(mode);
          state.timings[mode === 1 ? "filtered_compile_ms" : "nearest_compile_ms"] = performance.now() - t0;
          showInfo();
          setStatus("ready");
        } catch (e) {
          setStatus(e.message, true);
        }
        state.preparing = false;
        state.dirty = true;
      })();
    }
    v.mode = 0;
  }
  return v;
}

let last = null;
async function loop(now) {
  const continuous = $("continuous").checked;
  if (state.info && !state.busy && (continuous || state.dirty)) {
    state.dirty = false;
    try {
      await state.backend.frame(frameView());
      state.frames += 1;
    } catch (e) {
      setStatus(e.message, true);
    }
    if (continuous && last !== null) {
      state.intervals.push(now - last);
      if (state.intervals.length > 60) state.intervals.shift();
      const mean = state.intervals.reduce((a, b) => a + b, 0) / state.intervals.length;
      $("frame").textContent = `frame ${mean.toFixed(2)} ms (${(1000 / mean).toFixed(1)} fps, mean of ${state.intervals.length} frame intervals)`;
    }
    last = continuous ? now : null;
  }
  requestAnimationFrame(loop);
}

// `n` frames of the current view back to back, then a wait for the GPU: ms a frame.
async function measure(n = 60, overrides = {}) {
  const b = state.backend;
  const v = currentView(overrides);
  await b.finish();
  const t0 = performance.now();
  for (let i = 0; i < n; i++) {
    if (b.name === "webgpu" && b.offscreen) {
      const enc = await b.encode(v, b.measureTarget(v), "rgba8unorm");
      b.device.queue.submit([enc.finish()]);
    } else {
      await b.frame(v);
    }
  }
  await b.finish();
  const ms = (performance.now() - t0) / n;
  $("measured").textContent = `measured: ${ms.toFixed(2)} ms a frame over ${n} frames at ${$("view").width} x ${$("view").height} (${b.name})`;
  return ms;
}

// ---- start ---------------------------------------------------------------------------------

function fromQuery() {
  const set = (id, key = id) => {
    if (query.has(key)) {
      const e = $(id);
      if (e.type === "checkbox") e.checked = query.get(key) !== "0";
      else e.value = query.get(key);
    }
  };
  ["cell_size", "seed", "colors", "tile_size", "band", "mapping", "mapping_seed", "fractal", "octaves",
    "lacunarity", "gain", "layout", "sampling", "edges", "continuous"].forEach((k) => set(k));
  if (query.has("size")) {
    const [w, h] = query.get("size").split("x").map(Number);
    $("view").width = w;
    $("view").height = h;
  }
}

async function chooseBackend(canvas) {
  const wanted = query.get("backend");
  const offscreen = query.get("offscreen") === "1";
  if (wanted === "webgl2") return Gl2Backend.create(canvas);
  if (wanted === "webgpu") return GpuBackend.create(canvas, offscreen);
  try {
    return await GpuBackend.create(canvas, offscreen);
  } catch (e) {
    console.info(`WebGPU unavailable (${e.message}); WebGL2 instead`);
    return Gl2Backend.create(canvas);
  }
}

async function start() {
  state.wasm = await WangWasm.load("pkg/wangnoise_web.wasm");
  state.catalog = state.wasm.catalog();
  const noise = $("noise");
  for (const n of Object.keys(state.catalog.noises)) {
    noise.append(new Option(n, n));
  }
  noise.value = query.get("noise") || "perlin";
  const mappings = $("mappings");
  for (const m of state.catalog.mappings) mappings.append(new Option(m, m));
  fromQuery();
  showParams(noise.value);
  // The noise's own parameters by name (e.g. ?noise=worley&metric=manhattan&points=3).
  for (const input of $("params").querySelectorAll("[data-param]")) {
    const key = input.dataset.param;
    if (query.has(key)) {
      if (input.type === "checkbox") input.checked = query.get(key) !== "false" && query.get(key) !== "0";
      else input.value = query.get(key);
    }
  }
  noise.addEventListener("change", () => { showParams(noise.value); apply(); });
  for (const id of ["cell_size", "seed", "colors", "tile_size", "band", "mapping", "mapping_seed", "fractal",
    "octaves", "lacunarity", "gain"]) {
    $(id).addEventListener("change", () => apply());
  }
  for (const id of ["layout", "sampling", "edges"]) {
    $(id).addEventListener("change", () => { state.dirty = true; });
  }
  $("continuous").addEventListener("change", () => { state.intervals = []; state.dirty = true; });
  $("reset").addEventListener("click", resetView);
  $("measure").addEventListener("click", () => measure(120));
  const canvas = $("view");
  state.backend = await chooseBackend(canvas);
  $("backend").textContent = state.backend.name;
  if (!query.has("sampling")) {
    // The mip chain (filtered, alias-free) on a GPU, on both backends: its program compiles in
    // well under a second (docs/viewer.md, "Compile cost"). Software renderers (SwiftShader,
    // llvmpipe) start with nearest texels: there a filtered frame costs about 7x a nearest one.
    const software = /swiftshader|llvmpipe|lavapipe|software/i.test(state.backend.renderer);
    $("sampling").value = software ? "nearest" : "filtered";
  }
  resetView();
  bindPointer();
  await apply();
  requestAnimationFrame(loop);
}

// The page's face for scripts and tests (web/tests/).
window.wnViewer = {
  state,
  ready: null,
  // Set controls by id (e.g. {noise: "worley", cell_size: 32}), then rebuild.
  async set(values) {
    if (values.noise !== undefined && values.noise !== $("noise").value) {
      $("noise").value = values.noise;
      showParams(values.noise);
    }
    for (const [k, v] of Object.entries(values)) {
      if (k === "noise") continue;
      const e = $(k) || $(`p-${k}`);
      if (!e) throw new Error(`no control ${k}`);
      if (e.type === "checkbox") e.checked = !!v; else e.value = v === null ? "" : String(v);
    }
    await apply();
    if (state.error) throw new Error(state.error);
    return state.info;
  },
  setView(centre, scale) {
    state.view = { centre, scale };
    state.dirty = true;
    describeView();
  },
  // Render offscreen and read back (see currentView for the overrides) as a plain array.
  async read(overrides) {
    const v = currentView(overrides);
    const w = overrides.width || $("view").width;
    const h = overrides.height || $("view").height;
    return Array.from(await state.backend.read(v, w, h));
  },
  measure,
  request: () => state.request,
  mapFloats(request) {
    const m = state.wasm.maps(request);
    return { info: m.info, wang: Array.from(m.wang), periodic: Array.from(m.periodic) };
  },
  shaders: (request) => state.wasm.shaders(request),
};

window.wnViewer.ready = start().then(
  () => { if (state.error) throw new Error(state.error); return true; },
  (e) => { setStatus(e.message, true); throw e; },
);
