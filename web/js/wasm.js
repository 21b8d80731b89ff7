// The loader of the viewer's WebAssembly module (crates/wangnoise-web): a plain C ABI over
// linear memory, read by hand (docs/viewer.md, "Why no wasm-bindgen").
//
//   wn_alloc(len) -> ptr, wn_free(ptr, len)      memory for the request text
//   wn_request(job, ptr, len) -> 0 done | 1 refused (slot 0 holds {"error": ...})
//   wn_out_ptr(slot), wn_out_len(slot)           results, valid until the next request

const JOB = { catalog: 0, maps: 1, shaders: 2 };
const SLOT = { json: 0, wang: 1, periodic: 2, wgsl: 3, glslEs: 4, tables: 5 };

export class WangWasm {
  static async load(url) {
    const response = await fetch(url);
    if (!response.ok) {
      throw new Error(`${url}: HTTP ${response.status} (build it with ./scripts/build-web.sh)`);
    }
    const module = await WebAssembly.compile(await response.arrayBuffer());
    return new WangWasm(module);
  }

  constructor(module) {
    this.module = module;
    this.instantiate();
  }

  // A trap (a panic aborts) leaves the instance unusable: start a fresh one.
  instantiate() {
    this.exports = new WebAssembly.Instance(this.module, {}).exports;
  }

  bytes(slot) {
    const e = this.exports;
    return new Uint8Array(e.memory.buffer, e.wn_out_ptr(slot), e.wn_out_len(slot));
  }

  text(slot) {
    return new TextDecoder().decode(this.bytes(slot));
  }

  // A copy of a float slot (the memory may grow, and move, at the next request).
  floats(slot) {
    const e = this.exports;
    const len = e.wn_out_len(slot) / 4;
    return new Float32Array(e.memory.buffer, e.wn_out_ptr(slot), len).slice();
  }

  request(job, text) {
    const e = this.exports;
    const b = new TextEncoder().encode(text);
    const p = e.wn_alloc(b.length);
    new Uint8Array(e.memory.buffer, p, b.length).set(b);
    let status;
    try {
      status = e.wn_request(job, p, b.length);
    } catch (err) {
      this.instantiate();
      throw new Error(`the wasm module stopped (${err.message}); it was restarted`);
    }
    e.wn_free(p, b.length);
    const json = JSON.parse(this.text(SLOT.json));
    if (status !== 0) {
      throw new Error(json.error);
    }
    return json;
  }

  catalog() {
    return this.request(JOB.catalog, "");
  }

  // The Wang map's chain and the periodic texture's, levels concatenated (level l is
  // side >> l texels square), and what they are.
  maps(request) {
    const info = this.request(JOB.maps, JSON.stringify(request));
    return { info, wang: this.floats(SLOT.wang), periodic: this.floats(SLOT.periodic) };
  }

  // `wangnoise shader --lang wgsl` and `--lang glsl-es --tables-binding 1:0` of the same
  // parameters, and the table texture they read (`--tables-out`): info.table_rows rows of
  // info.table_width uint32.
  shaders(request) {
    const info = this.request(JOB.shaders, JSON.stringify(request));
    const b = this.bytes(SLOT.tables);
    const tables = new Uint32Array(b.buffer, b.byteOffset, b.byteLength / 4).slice();
    return { info, wgsl: this.text(SLOT.wgsl), glslEs: this.text(SLOT.glslEs), tables };
  }
}

// Level offsets (in floats) of a chain of `levels` levels from `side` texels square.
export function levelOffsets(side, levels) {
  const out = [];
  let at = 0;
  for (let l = 0; l < levels; l++) {
    const s = side >> l;
    out.push({ offset: at, side: s });
    at += s * s;
  }
  return out;
}
