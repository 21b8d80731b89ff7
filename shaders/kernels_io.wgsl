// ---------------------------------------------------------------------------------------------
// kernels_io.wgsl: the runner's job and its buffers (crates/wangnoise-gpu, compute.rs' Job),
// shared by the field kernels (kernels.wgsl) and the hash kernel (kernels_hash.wgsl).
// ---------------------------------------------------------------------------------------------

struct WnJob {
    mode: u32,
    count: u32,
    width: u32,
    height: u32,
    origin: vec2<i32>,
    row_stride: u32,
    pad: u32,
}

@group(0) @binding(1) var<uniform> wn_job: WnJob;
@group(0) @binding(2) var<storage, read> wn_input: array<u32>;
@group(0) @binding(3) var<storage, read_write> wn_output: array<u32>;
