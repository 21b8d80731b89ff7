//! # wangnoise-gpu
//!
//! Runs the wangnoise WGSL library (`shaders/`, assembled by `wangnoise-shaders`) on any wgpu
//! adapter: hashes over arrays, the field at points, regions of pixels (the Wang map itself,
//! or any region of the plane by direct evaluation), and the plane rendered by a fragment
//! shader that reads a Wang map through the tile mapping. The tests prove each against the CPU
//! library on Mesa's lavapipe (software Vulkan).
//!
//! One compiled pipeline serves every noise, seed and mapping: the parameters travel in a
//! storage buffer (the *blob*, see `wangnoise_shaders::blob`), read by the interpreter
//! (`shaders/interpret.wgsl`). [`Gpu::specialised`] compiles instead one field's specialised
//! module, what `wangnoise shader` exports, so the tests prove that path too.

mod specialised;
pub use specialised::Specialised;

use std::sync::OnceLock;
use std::time::{Duration, Instant};
use wgpu::util::DeviceExt;

pub use wangnoise_shaders::{build_blob, lower, GpuAddressing, GpuProgram, MappingParams};

/// Why the GPU could not be used.
#[derive(Debug, Clone)]
pub enum GpuError {
    /// No adapter (no driver, or no GPU and no software rasterizer).
    NoAdapter(String),
    /// Device request or shader compilation failed.
    Device(String),
}

impl std::fmt::Display for GpuError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GpuError::NoAdapter(e) => write!(
                f,
                "no GPU adapter found ({e}); install a Vulkan driver, e.g. Mesa's lavapipe: apt-get install mesa-vulkan-drivers libvulkan1 (scripts/test.sh does)"
            ),
            GpuError::Device(e) => write!(f, "GPU device error: {e}"),
        }
    }
}

impl std::error::Error for GpuError {}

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
    /// in (tx, ty, axis) -> (W | E << 8 | N << 16 | S << 24, col, row, edge(tx, ty, axis)) under the
    /// blob's mapping.
    Tile = 4,
    /// in (a, b, p) -> (pair_index(a, b), pair_at(p)).
    Pairs = 5,
    /// in (x, y, z) -> (bits of (x/2^32) * (y/2^32) in f64, bits of z/2^32 in f64).
    F64 = 6,
    /// in (i, j) -> key of (i, j) under the first layer's addressing of the blob's field.
    Key = 7,
}

/// Texture filtering of the map when rendering the plane.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Filter {
    Nearest,
    Bilinear,
}

/// Fragment shaders of the render module.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(usize)]
pub enum Fragment {
    /// The plane through the Wang sampler (`wn_texture_sample`).
    Wang,
    /// The plain texture repeated (`textureSample`).
    Plain,
    /// `samples` reads per fragment through the Wang sampler.
    WangMulti,
    /// `samples` reads per fragment of the plain texture (`textureSampleGrad`).
    PlainMulti,
    /// Direct evaluation of the blob's field per fragment.
    Noise,
    /// The plane through the tile-aware chain sampler (`wn_texture_sample_mips_grad`) with the
    /// view's exact derivatives (`View::scale_y` for anisotropic views).
    WangMips,
    /// The plain texture repeated, with explicit derivatives (`textureSampleGrad`).
    PlainGrad,
}

impl Fragment {
    fn entry(self) -> &'static str {
        match self {
            Fragment::Wang => "wn_wang_fs",
            Fragment::Plain => "wn_plain_fs",
            Fragment::WangMulti => "wn_wang_multi_fs",
            Fragment::PlainMulti => "wn_plain_multi_fs",
            Fragment::Noise => "wn_noise_fs",
            Fragment::WangMips => "wn_wang_mips_fs",
            Fragment::PlainGrad => "wn_plain_grad_fs",
        }
    }
}

/// What a render reads and where it looks.
#[derive(Debug, Clone, Copy)]
pub struct View {
    /// Plane pixel coordinates of the target's top-left corner.
    pub origin: [f32; 2],
    /// Plane pixels per target pixel.
    pub scale: f32,
    pub width: u32,
    pub height: u32,
    pub filter: Filter,
    /// Reads per fragment for the multi-sample fragments.
    pub samples: u32,
}

impl View {
    /// Plane pixels per target pixel down, where it differs from `scale` (anisotropic views of
    /// `Fragment::WangMips`); set with [`Gpu::render_plane_stretched`].
    fn uniform(&self, map_side: u32, scale_y: f32) -> ViewUniform {
        ViewUniform {
            origin: self.origin,
            scale: self.scale,
            inv_side: 1.0 / map_side as f32,
            samples: self.samples,
            pad: [scale_y.to_bits(), 0, 0],
        }
    }
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Job {
    mode: u32,
    count: u32,
    width: u32,
    height: u32,
    origin: [i32; 2],
    row_stride: u32,
    pad: u32,
}

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct ViewUniform {
    origin: [f32; 2],
    scale: f32,
    inv_side: f32,
    samples: u32,
    pad: [u32; 3],
}

/// The compute module; each pipeline is compiled on first use (a driver compiles only what
/// its entry point reaches, so the hash kernel alone is quick to build).
struct Compute {
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    hash: OnceLock<wgpu::ComputePipeline>,
    points: OnceLock<wgpu::ComputePipeline>,
    region: OnceLock<wgpu::ComputePipeline>,
}

#[derive(Clone, Copy)]
enum Kernel {
    Hash,
    Points,
    Region,
}

/// The render module; each fragment's pipeline is compiled on first use.
struct Render {
    layout: wgpu::BindGroupLayout,
    pipeline_layout: wgpu::PipelineLayout,
    module: wgpu::ShaderModule,
    pipelines: [OnceLock<wgpu::RenderPipeline>; 7],
}

/// A device with the library's pipelines (compiled on first use).
pub struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    filterable_f32: bool,
    compute: OnceLock<Compute>,
    render: OnceLock<Render>,
}

const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;

impl Gpu {
    /// The first adapter wgpu finds (`WGPU_BACKEND`, `WGPU_ADAPTER_NAME` are honoured).
    pub fn new() -> Result<Gpu, GpuError> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| GpuError::NoAdapter(e.to_string()))?;
        let info = adapter.get_info();
        let filterable_f32 = adapter.features().contains(wgpu::Features::FLOAT32_FILTERABLE);
        let mut required_features = wgpu::Features::empty();
        if filterable_f32 {
            required_features |= wgpu::Features::FLOAT32_FILTERABLE;
        }
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("wangnoise"),
            required_features,
            required_limits: adapter.limits(),
            ..Default::default()
        }))
        .map_err(|e| GpuError::Device(e.to_string()))?;
        Ok(Gpu { device, queue, info, filterable_f32, compute: OnceLock::new(), render: OnceLock::new() })
    }

    /// A process-wide device, created once (tests and benchmarks share it).
    pub fn shared() -> Result<&'static Gpu, GpuError> {
        static GPU: OnceLock<Result<Gpu, GpuError>> = OnceLock::new();
        GPU.get_or_init(Gpu::new).as_ref().map_err(|e| e.clone())
    }

    /// "name (backend, device type, driver)".
    pub fn adapter_name(&self) -> String {
        let i = &self.info;
        format!("{} ({:?}, {:?}, {} {})", i.name, i.backend, i.device_type, i.driver, i.driver_info)
    }

    /// Whether R32Float maps can be filtered bilinearly (else bilinear renders are refused).
    pub fn filterable_f32(&self) -> bool {
        self.filterable_f32
    }

    pub fn device(&self) -> &wgpu::Device {
        &self.device
    }

    fn shader(&self, label: &str, src: String) -> wgpu::ShaderModule {
        self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(src.into()),
        })
    }

    fn compute(&self) -> &Compute {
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
            Compute {
                layout,
                pipeline_layout: pl,
                module,
                hash: OnceLock::new(),
                points: OnceLock::new(),
                region: OnceLock::new(),
            }
        })
    }

    fn kernel(&self, which: Kernel) -> &wgpu::ComputePipeline {
        let c = self.compute();
        let (cell, entry) = match which {
            Kernel::Hash => (&c.hash, "wn_hash_main"),
            Kernel::Points => (&c.points, "wn_points_main"),
            Kernel::Region => (&c.region, "wn_region_main"),
        };
        cell.get_or_init(|| {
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

    fn storage(&self, label: &str, words: &[u32]) -> wgpu::Buffer {
        let data: &[u32] = if words.is_empty() { &[0] } else { words };
        self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(data),
            usage: wgpu::BufferUsages::STORAGE,
        })
    }

    /// The compute kernels' bindings for one job: blob, job, input and an output buffer of
    /// `out_bytes` (storage, plus `extra` usages); returns the output and the bind group (which
    /// keeps the other buffers alive).
    fn job_bindings(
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
    fn run_kernel(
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

    fn read_back(&self, mut enc: wgpu::CommandEncoder, src: &wgpu::Buffer, size: u64) -> Vec<u32> {
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("staging"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        enc.copy_buffer_to_buffer(src, 0, &staging, 0, size);
        self.queue.submit([enc.finish()]);
        self.map_read(&staging)
    }

    fn map_read(&self, staging: &wgpu::Buffer) -> Vec<u32> {
        let slice = staging.slice(..);
        slice.map_async(wgpu::MapMode::Read, |r| r.expect("map the read-back buffer"));
        self.device.poll(wgpu::PollType::wait_indefinitely()).expect("GPU poll");
        let view = slice.get_mapped_range().expect("mapped range");
        let words = bytemuck::cast_slice::<u8, u32>(&view).to_vec();
        drop(view);
        staging.unmap();
        words
    }

    /// Dispatch size for `count` items of 64 invocations; returns (groups, row stride).
    fn linear_groups(count: usize) -> ([u32; 2], u32) {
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
        let out = self.run_kernel(self.kernel(Kernel::Hash), job, blob, &flat, groups, input.len() * 4);
        out.chunks_exact(4).take(input.len()).map(|c| [c[0], c[1], c[2], c[3]]).collect()
    }

    /// The blob's field at points in plane pixel coordinates (`wn_noise`).
    pub fn points(&self, blob: &[u32], points: &[[f32; 2]]) -> Vec<f32> {
        let (groups, stride) = Self::linear_groups(points.len());
        let job = Job {
            mode: 0,
            count: points.len() as u32,
            width: 0,
            height: 0,
            origin: [0, 0],
            row_stride: stride,
            pad: 0,
        };
        let flat: Vec<u32> = points.iter().flat_map(|p| [p[0].to_bits(), p[1].to_bits()]).collect();
        let out = self.run_kernel(self.kernel(Kernel::Points), job, blob, &flat, groups, points.len());
        out.iter().take(points.len()).map(|&w| f32::from_bits(w)).collect()
    }

    /// `width x height` pixels of the blob's field whose top-left pixel is `(x0, y0)`, row by
    /// row: with Wang-map addressing and origin (0, 0), the Wang map itself.
    pub fn region(&self, blob: &[u32], x0: i32, y0: i32, width: u32, height: u32) -> Vec<f32> {
        let job = Job { mode: 0, count: 0, width, height, origin: [x0, y0], row_stride: 0, pad: 0 };
        let groups = [width.div_ceil(8), height.div_ceil(8)];
        let n = (width * height) as usize;
        let out = self.run_kernel(self.kernel(Kernel::Region), job, blob, &[], groups, n);
        out.iter().take(n).map(|&w| f32::from_bits(w)).collect()
    }

    /// The Wang map of a blob built with Wang-map addressing, generated by the compute shader.
    pub fn generate_map(&self, blob: &[u32]) -> Vec<f32> {
        let side = blob[2] * blob[2] * blob[3];
        self.region(blob, 0, 0, side, side)
    }

    fn render(&self) -> &Render {
        self.render.get_or_init(|| {
            let blob = wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Storage { read_only: true },
                has_dynamic_offset: false,
                min_binding_size: None,
            };
            self.render_state(wangnoise_shaders::render_module(), blob)
        })
    }

    /// A render module and its layout: binding 0 (the blob, or a specialised module's tables)
    /// of type `data`, the view, the map and its sampler.
    fn render_state(&self, src: String, data: wgpu::BindingType) -> Render {
        {
            let module = self.shader("wangnoise render", src);
            let fs = wgpu::ShaderStages::FRAGMENT;
            let layout = self.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some("wangnoise render"),
                entries: &[
                    wgpu::BindGroupLayoutEntry { binding: 0, visibility: fs, ty: data, count: None },
                    wgpu::BindGroupLayoutEntry {
                        binding: 1,
                        visibility: fs,
                        ty: wgpu::BindingType::Buffer {
                            ty: wgpu::BufferBindingType::Uniform,
                            has_dynamic_offset: false,
                            min_binding_size: None,
                        },
                        count: None,
                    },
                    wgpu::BindGroupLayoutEntry {
                        binding: 2,
                        visibility: fs,
                        ty: wgpu::BindingType::Texture {
                            sample_type: wgpu::TextureSampleType::Float { filterable: self.filterable_f32 },
                            view_dimension: wgpu::TextureViewDimension::D2,
                            multisampled: false,
                        },
                        count: None,
                    },
                    wgpu::BindGroupLayoutEntry {
                        binding: 3,
                        visibility: fs,
                        ty: wgpu::BindingType::Sampler(if self.filterable_f32 {
                            wgpu::SamplerBindingType::Filtering
                        } else {
                            wgpu::SamplerBindingType::NonFiltering
                        }),
                        count: None,
                    },
                ],
            });
            let pl = self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("wangnoise render"),
                bind_group_layouts: &[Some(&layout)],
                immediate_size: 0,
            });
            Render { layout, pipeline_layout: pl, module, pipelines: Default::default() }
        }
    }

    /// A single-channel map as an R32Float texture with `levels` mip levels (level 0 is `map`,
    /// each further level the 2x2 box average of the one before).
    pub fn map_texture(&self, map: &[f32], side: u32, levels: u32) -> wgpu::Texture {
        let tex = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("wang map"),
            size: wgpu::Extent3d { width: side, height: side, depth_or_array_layers: 1 },
            mip_level_count: levels,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let mut level = map.to_vec();
        let mut s = side;
        for l in 0..levels {
            self.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &tex,
                    mip_level: l,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(&level),
                wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(s * 4), rows_per_image: Some(s) },
                wgpu::Extent3d { width: s, height: s, depth_or_array_layers: 1 },
            );
            if l + 1 < levels {
                level = downsample(&level, s as usize);
                s /= 2;
            }
        }
        tex
    }

    /// Renders `frag` into a `view.width x view.height` R32Float target and reads it back.
    /// `map` is the texture the Wang/plain fragments read (`map_side` pixels square).
    pub fn render_plane(
        &self,
        frag: Fragment,
        blob: &[u32],
        map: &wgpu::Texture,
        map_side: u32,
        view: &View,
    ) -> Vec<f32> {
        self.render_plane_stretched(frag, blob, map, map_side, view, 0.0)
    }

    /// As [`Gpu::render_plane`], with `scale_y` plane pixels per target pixel down (0: the
    /// view's `scale`): anisotropic views of `Fragment::WangMips`.
    pub fn render_plane_stretched(
        &self,
        frag: Fragment,
        blob: &[u32],
        map: &wgpu::Texture,
        map_side: u32,
        view: &View,
        scale_y: f32,
    ) -> Vec<f32> {
        let (target, bind) = self.render_setup(blob, map, map_side, view, scale_y);
        let enc = self.encode_render(frag, &target, &bind, 1);
        self.read_target(enc, &target, view)
    }

    /// A single-channel chain as an R32Float texture with its levels as given (`levels[l]` of
    /// `side >> l` texels square: `wangnoise::raster::MipChain::levels`).
    pub fn chain_texture(&self, levels: &[Vec<f32>], side: u32) -> wgpu::Texture {
        let tex = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("wang chain"),
            size: wgpu::Extent3d { width: side, height: side, depth_or_array_layers: 1 },
            mip_level_count: levels.len() as u32,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (l, level) in levels.iter().enumerate() {
            let s = side >> l;
            assert_eq!(level.len(), (s * s) as usize, "level {l}");
            self.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &tex,
                    mip_level: l as u32,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(level),
                wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(s * 4), rows_per_image: Some(s) },
                wgpu::Extent3d { width: s, height: s, depth_or_array_layers: 1 },
            );
        }
        tex
    }

    /// Median wall time of one render of `frag`, over `runs` runs after `warmup`.
    pub fn time_render(
        &self,
        frag: Fragment,
        blob: &[u32],
        map: &wgpu::Texture,
        map_side: u32,
        view: &View,
        warmup: u32,
        runs: u32,
    ) -> Duration {
        let (target, bind) = self.render_setup(blob, map, map_side, view, 0.0);
        self.median_submit(warmup, runs, || self.encode_render(frag, &target, &bind, 1))
    }

    /// Median wall time of submitting what `encode` records and waiting for it, over `runs`
    /// runs after `warmup`.
    fn median_submit(&self, warmup: u32, runs: u32, encode: impl Fn() -> wgpu::CommandEncoder) -> Duration {
        let mut times = Vec::new();
        for i in 0..warmup + runs {
            let enc = encode();
            let t = Instant::now();
            self.queue.submit([enc.finish()]);
            self.device.poll(wgpu::PollType::wait_indefinitely()).expect("GPU poll");
            if i >= warmup {
                times.push(t.elapsed());
            }
        }
        times.sort();
        times[times.len() / 2]
    }

    fn render_setup(
        &self,
        blob: &[u32],
        map: &wgpu::Texture,
        map_side: u32,
        view: &View,
        scale_y: f32,
    ) -> (wgpu::Texture, wgpu::BindGroup) {
        let blob_buf = self.storage("blob", blob);
        self.render_setup_with(self.render(), blob_buf.as_entire_binding(), map, map_side, view, scale_y)
    }

    /// The target and bind group of a render of `r` with `data` at binding 0.
    fn render_setup_with(
        &self,
        r: &Render,
        data: wgpu::BindingResource,
        map: &wgpu::Texture,
        map_side: u32,
        view: &View,
        scale_y: f32,
    ) -> (wgpu::Texture, wgpu::BindGroup) {
        if view.filter == Filter::Bilinear {
            assert!(self.filterable_f32, "this adapter cannot filter R32Float textures (FLOAT32_FILTERABLE)");
        }
        let filter = match view.filter {
            Filter::Nearest => wgpu::FilterMode::Nearest,
            Filter::Bilinear => wgpu::FilterMode::Linear,
        };
        let sampler = self.device.create_sampler(&wgpu::SamplerDescriptor {
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            mag_filter: filter,
            min_filter: filter,
            mipmap_filter: match view.filter {
                Filter::Nearest => wgpu::MipmapFilterMode::Nearest,
                Filter::Bilinear => wgpu::MipmapFilterMode::Linear,
            },
            ..Default::default()
        });
        let uniform = view.uniform(map_side, scale_y);
        let view_buf = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("view"),
            contents: bytemuck::bytes_of(&uniform),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let map_view = map.create_view(&Default::default());
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &r.layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: data },
                wgpu::BindGroupEntry { binding: 1, resource: view_buf.as_entire_binding() },
                wgpu::BindGroupEntry { binding: 2, resource: wgpu::BindingResource::TextureView(&map_view) },
                wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::Sampler(&sampler) },
            ],
        });
        (self.target(view), bind)
    }

    /// The R32Float render target of a view.
    fn target(&self, view: &View) -> wgpu::Texture {
        self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("target"),
            size: wgpu::Extent3d { width: view.width, height: view.height, depth_or_array_layers: 1 },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: TARGET_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        })
    }

    /// A render pass into `tv`, cleared to black.
    fn clear_pass<'e>(enc: &'e mut wgpu::CommandEncoder, tv: &wgpu::TextureView) -> wgpu::RenderPass<'e> {
        enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: None,
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: tv,
                depth_slice: None,
                resolve_target: None,
                ops: wgpu::Operations { load: wgpu::LoadOp::Clear(wgpu::Color::BLACK), store: wgpu::StoreOp::Store },
            })],
            depth_stencil_attachment: None,
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }

    fn pipeline(&self, f: Fragment) -> &wgpu::RenderPipeline {
        self.pipeline_of(self.render(), f)
    }

    fn pipeline_of<'a>(&self, r: &'a Render, f: Fragment) -> &'a wgpu::RenderPipeline {
        r.pipelines[f as usize]
            .get_or_init(|| self.render_pipeline(&r.pipeline_layout, &r.module, "wn_fullscreen_vs", f.entry()))
    }

    /// A render pipeline into the R32Float target, no vertex buffers.
    fn render_pipeline(
        &self,
        layout: &wgpu::PipelineLayout,
        module: &wgpu::ShaderModule,
        vs: &str,
        fs: &str,
    ) -> wgpu::RenderPipeline {
        self.device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(fs),
            layout: Some(layout),
            vertex: wgpu::VertexState {
                module,
                entry_point: Some(vs),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: Default::default(),
            depth_stencil: None,
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module,
                entry_point: Some(fs),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: TARGET_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        })
    }

    fn encode_render(
        &self,
        frag: Fragment,
        target: &wgpu::Texture,
        bind: &wgpu::BindGroup,
        passes: u32,
    ) -> wgpu::CommandEncoder {
        self.encode_render_with(self.pipeline(frag), target, bind, passes)
    }

    fn encode_render_with(
        &self,
        pipeline: &wgpu::RenderPipeline,
        target: &wgpu::Texture,
        bind: &wgpu::BindGroup,
        passes: u32,
    ) -> wgpu::CommandEncoder {
        let tv = target.create_view(&Default::default());
        let mut enc = self.device.create_command_encoder(&Default::default());
        for _ in 0..passes {
            let mut pass = Self::clear_pass(&mut enc, &tv);
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, bind, &[]);
            pass.draw(0..3, 0..1);
        }
        enc
    }

    fn read_target(&self, mut enc: wgpu::CommandEncoder, target: &wgpu::Texture, view: &View) -> Vec<f32> {
        let row = (view.width * 4).div_ceil(256) * 256;
        let size = (row * view.height) as u64;
        let staging = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("staging"),
            size,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        enc.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: target,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &staging,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(view.height),
                },
            },
            wgpu::Extent3d { width: view.width, height: view.height, depth_or_array_layers: 1 },
        );
        self.queue.submit([enc.finish()]);
        let words = self.map_read(&staging);
        let stride = (row / 4) as usize;
        let mut out = Vec::with_capacity((view.width * view.height) as usize);
        for y in 0..view.height as usize {
            out.extend(words[y * stride..y * stride + view.width as usize].iter().map(|&w| f32::from_bits(w)));
        }
        out
    }

    /// Median wall time of one dispatch of the region kernel (`width x height` pixels).
    pub fn time_region(&self, blob: &[u32], width: u32, height: u32, warmup: u32, runs: u32) -> Duration {
        let job = Job { mode: 0, count: 0, width, height, origin: [0, 0], row_stride: 0, pad: 0 };
        let (_out, bind) = self.job_bindings(job, blob, &[0], (width * height * 4) as u64, wgpu::BufferUsages::empty());
        let groups = [width.div_ceil(8), height.div_ceil(8)];
        self.median_submit(warmup, runs, || self.dispatch(self.kernel(Kernel::Region), &bind, groups))
    }

    fn dispatch(
        &self,
        pipeline: &wgpu::ComputePipeline,
        bind: &wgpu::BindGroup,
        groups: [u32; 2],
    ) -> wgpu::CommandEncoder {
        self.dispatch3(pipeline, bind, [groups[0], groups[1], 1])
    }
}

/// A user's compute pipeline with its bindings ([`Gpu::run_custom`]).
struct Custom {
    pipeline: wgpu::ComputePipeline,
    bind: wgpu::BindGroup,
    out: wgpu::Buffer,
    size: u64,
}

/// 2x2 box average of a `side x side` image.
pub fn downsample(img: &[f32], side: usize) -> Vec<f32> {
    let h = side / 2;
    let mut out = vec![0.0; h * h];
    for y in 0..h {
        for x in 0..h {
            let a = img[2 * y * side + 2 * x] + img[2 * y * side + 2 * x + 1];
            let b = img[(2 * y + 1) * side + 2 * x] + img[(2 * y + 1) * side + 2 * x + 1];
            out[y * h + x] = (a + b) * 0.25;
        }
    }
    out
}

impl Gpu {
    /// Runs a user's compute shader (`src`, entry `entry`) whose bindings are
    /// `@group(0) @binding(0) var<storage, read_write> out: array<u32>` of `out_words` words
    /// and, with `tables`, the table texture of that program at `@group(0) @binding(1)`, and
    /// reads `out` back: how the tests run an exported include as a user would.
    pub fn run_custom(
        &self,
        src: &str,
        entry: &str,
        out_words: usize,
        groups: [u32; 3],
        tables: Option<&GpuProgram>,
    ) -> Vec<u32> {
        let c = self.custom(src, entry, out_words, tables);
        let enc = self.dispatch3(&c.pipeline, &c.bind, groups);
        self.read_back(enc, &c.out, c.size)
    }

    /// A user's compute shader as for [`Gpu::run_custom`]: the wall time of compiling it (module
    /// and pipeline), and the median time of one dispatch over `runs` after `warmup`.
    pub fn time_custom(
        &self,
        src: &str,
        entry: &str,
        out_words: usize,
        groups: [u32; 3],
        tables: Option<&GpuProgram>,
        warmup: u32,
        runs: u32,
    ) -> (Duration, Duration) {
        let t = Instant::now();
        let c = self.custom(src, entry, out_words, tables);
        let compile = t.elapsed();
        (compile, self.median_submit(warmup, runs, || self.dispatch3(&c.pipeline, &c.bind, groups)))
    }

    /// Renders a user's material shader (`src`: vertex entry `vs`, fragment entry `fs`) into a
    /// `width x height` R32Float target, with the map at `@group(2) @binding(0)` and a nearest,
    /// repeating sampler at `@group(2) @binding(1)` (groups 0 and 1 empty, as a Bevy material's
    /// own bindings), and reads the target back: how the tests run docs/shaders.md's WGSL snippet.
    pub fn render_material(
        &self,
        src: &str,
        vs: &str,
        fs: &str,
        map: &wgpu::Texture,
        width: u32,
        height: u32,
    ) -> Vec<f32> {
        let module = self.shader("material", src.to_string());
        let stage = wgpu::ShaderStages::FRAGMENT;
        let empty =
            self.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor { label: None, entries: &[] });
        let layout = self.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("material"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: stage,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: stage,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::NonFiltering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("material"),
            bind_group_layouts: &[Some(&empty), Some(&empty), Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = self.render_pipeline(&pipeline_layout, &module, vs, fs);
        let sampler = self.device.create_sampler(&wgpu::SamplerDescriptor {
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            ..Default::default()
        });
        let map_view = map.create_view(&Default::default());
        let group0 =
            self.device.create_bind_group(&wgpu::BindGroupDescriptor { label: None, layout: &empty, entries: &[] });
        let group2 = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(&map_view) },
                wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::Sampler(&sampler) },
            ],
        });
        let view = View { origin: [0.0; 2], scale: 1.0, width, height, filter: Filter::Nearest, samples: 1 };
        let target = self.target(&view);
        let tv = target.create_view(&Default::default());
        let mut enc = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = Self::clear_pass(&mut enc, &tv);
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &group0, &[]);
            pass.set_bind_group(1, &group0, &[]);
            pass.set_bind_group(2, &group2, &[]);
            pass.draw(0..3, 0..1);
        }
        self.read_target(enc, &target, &view)
    }

    fn dispatch3(
        &self,
        pipeline: &wgpu::ComputePipeline,
        bind: &wgpu::BindGroup,
        groups: [u32; 3],
    ) -> wgpu::CommandEncoder {
        let mut enc = self.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_compute_pass(&Default::default());
            pass.set_pipeline(pipeline);
            pass.set_bind_group(0, bind, &[]);
            pass.dispatch_workgroups(groups[0], groups[1], groups[2]);
        }
        enc
    }

    fn custom(&self, src: &str, entry: &str, out_words: usize, tables: Option<&GpuProgram>) -> Custom {
        let module = self.shader("custom", src.to_string());
        let pipeline = self.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some(entry),
            layout: None,
            module: &module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            cache: None,
        });
        let size = (out_words.max(1) * 4) as u64;
        let out = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("out"),
            size,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let table_view = tables.filter(|p| !p.tables.is_empty()).map(|p| self.table_texture(p));
        let mut entries = vec![wgpu::BindGroupEntry { binding: 0, resource: out.as_entire_binding() }];
        if let Some(v) = &table_view {
            entries.push(wgpu::BindGroupEntry { binding: 1, resource: wgpu::BindingResource::TextureView(v) });
        }
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        });
        Custom { pipeline, bind, out, size }
    }
}
