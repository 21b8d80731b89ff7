//! The hash kernel: the library's hashes, tile mappings, keys and Poisson counts over arrays,
//! their parameters read from a blob by the interpreter's loaders (shaders/interpret.wgsl), so
//! that one pipeline tests every mapping and addressing. Fields themselves run on specialised
//! modules (specialised.rs).

use super::*;

/// Hash functions the hash kernel runs, four words in and out per item.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum HashMode {
    /// in (x, y, z) -> pcg3d.
    Pcg3d = 0,
    /// in (x, y) -> pcg2d.
    Pcg2d = 1,
    /// in 4 words -> md5_words.
    Md5 = 2,
    /// in (x, m, y, n) -> (bbs(x, m), wrap(y as i32, n), hash_color(x, n)).
    BbsWrapColor = 3,
    /// in (tx, ty, axis, v) -> (W | E << 8 | N << 16 | S << 24, col, row, edge(tx, ty, axis)) under
    /// the blob's mapping; with v > 0 the tile's variant among v in place of the edge.
    Tile = 4,
    /// in (a, b, p) -> (pair_index(a, b), pair_at(p)).
    Pairs = 5,
    /// in (x, y, z) -> (bits of (x/2^32) * (y/2^32) in f64, bits of z/2^32 in f64).
    F64 = 6,
    /// in (i, j) -> key of (i, j) under the first layer's addressing of the blob's field.
    Key = 7,
    /// in (state, exp(-mean) as f64 bits high, low, generator: 0 Gabor's, 1 Worley's) -> (Knuth's
    /// Poisson count, the generator's state after it).
    Poisson = 8,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
pub(crate) struct Job {
    pub(crate) mode: u32,
    pub(crate) count: u32,
    pub(crate) width: u32,
    pub(crate) height: u32,
    pub(crate) origin: [i32; 2],
    pub(crate) row_stride: u32,
    pub(crate) pad: u32,
}

impl Job {
    /// `count` points, dispatched in rows of `row_stride` threads.
    pub(crate) fn points(count: usize, row_stride: u32) -> Job {
        Job { mode: 0, count: count as u32, width: 0, height: 0, origin: [0, 0], row_stride, pad: 0 }
    }

    /// A `width x height` region of pixels whose top-left pixel is `origin`.
    pub(crate) fn region(width: u32, height: u32, origin: [i32; 2]) -> Job {
        Job { mode: 0, count: 0, width, height, origin, row_stride: 0, pad: 0 }
    }
}

/// The hash kernel's module and pipeline (a driver compiles only what its entry point
/// reaches, so it is quick to build).
pub(crate) struct Compute {
    pub(crate) layout: wgpu::BindGroupLayout,
    pub(crate) pipeline_layout: wgpu::PipelineLayout,
    pub(crate) module: wgpu::ShaderModule,
    pub(crate) hash: OnceLock<wgpu::ComputePipeline>,
}

impl Gpu {
    pub(crate) fn compute(&self) -> &Compute {
        self.compute.get_or_init(|| {
            let module = self.shader("wangnoise kernels", wangnoise_shaders::compute_module());
            let storage = |binding, read_only| wgpu::BindGroupLayoutEntry {
                binding,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Storage { read_only },
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            };
            let layout = self.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("wangnoise kernels"),
                entries: &[
                    storage(0, true),
                    wgpu::BindGroupLayoutEntry {
                        binding: 1,
                        visibility: wgpu::ShaderStages::COMPUTE,
                        ty: wgpu::BindingType::Buffer {
                            ty: wgpu::BufferBindingType::Uniform,
                            has_dynamic_offset: false,
                            min_binding_size: None,
                        },
                        count: None,
                    },
                    storage(2, true),
                    storage(3, false),
                ],
            });
            let pl = self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("wangnoise kernels"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
            Compute { layout, pipeline_layout: pl, module, hash: OnceLock::new() }
        })
    }

    /// The hash kernel's pipeline, compiled on first use.
    pub(crate) fn hash_kernel(&self) -> &wgpu::ComputePipeline {
        let c = self.compute();
        let entry = "wn_hash_main";
        c.hash.get_or_init(|| {
            self.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&c.pipeline_layout),
                module: &c.module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        })
    }

    /// The compute kernels' bindings for one job: blob, job, input and an output buffer of
    /// `out_bytes` (storage, plus `extra` usages); returns the output and the bind group (which
    /// keeps the other buffers alive).
    pub(crate) fn job_bindings(
        &self,
        job: Job,
        blob: &[u32],
        input: &[u32],
        out_bytes: u64,
        extra: wgpu::BufferUsages,
    ) -> (wgpu::Buffer, wgpu::BindGroup) {
        let blob_buf = self.storage("blob", blob);
        let input_buf = self.storage("input", input);
        let job_buf = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("job"),
            contents: bytemuck::bytes_of(&job),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let out = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("output"),
            size: out_bytes,
            usage: wgpu::BufferUsages::STORAGE | extra,
            mapped_at_creation: false,
        });
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &self.compute().layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: blob_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 1, resource: job_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: input_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 3, resource: out.as_entire_binding() },
            ],
        });
        (out, bind)
    }

    /// Runs one compute dispatch and reads back `out_words` words.
    pub(crate) fn run_kernel(
        &self,
        pipeline: &wgpu::ComputePipeline,
        job: Job,
        blob: &[u32],
        input: &[u32],
        groups: [u32; 2],
        out_words: usize,
    ) -> Vec<u32> {
        let size = (out_words.max(1) * 4) as u64;
        let (out, bind) = self.job_bindings(job, blob, input, size, wgpu::BufferUsages::COPY_SRC);
        let enc = self.dispatch(pipeline, &bind, groups);
        self.read_back(enc, &out, size)
    }

    /// Dispatch size for `count` items of 64 invocations; returns (groups, row stride).
    pub(crate) fn linear_groups(count: usize) -> ([u32; 2], u32) {
        let groups = count.div_ceil(64).max(1) as u32;
        let gx = groups.min(65535);
        ([gx, groups.div_ceil(gx)], gx * 64)
    }

    /// Runs a hash over `input` (four words an item), with `blob` for the modes that read it.
    pub fn hash(&self, mode: HashMode, input: &[[u32; 4]], blob: &[u32]) -> Vec<[u32; 4]> {
        let (groups, stride) = Self::linear_groups(input.len());
        let job = Job {
            mode: mode as u32,
            count: input.len() as u32,
            width: 0,
            height: 0,
            origin: [0, 0],
            row_stride: stride,
            pad: 0,
        };
        let flat: Vec<u32> = input.iter().flatten().copied().collect();
        let out = self.run_kernel(self.hash_kernel(), job, blob, &flat, groups, input.len() * 4);
        out.chunks_exact(4).take(input.len()).map(|c| [c[0], c[1], c[2], c[3]]).collect()
    }

    pub(crate) fn dispatch(
        &self,
        pipeline: &wgpu::ComputePipeline,
        bind: &wgpu::BindGroup,
        groups: [u32; 2],
    ) -> wgpu::CommandEncoder {
        self.dispatch3(pipeline, bind, [groups[0], groups[1], 1])
    }
}
