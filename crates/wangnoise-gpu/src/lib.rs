//! # wangnoise-gpu
//!
//! Runs the wangnoise WGSL library (`shaders/`, assembled by `wangnoise-shaders`) on any wgpu
//! adapter: hashes over arrays, the field at points, regions of pixels (the Wang map itself,
//! or any region of the plane by direct evaluation), and the plane rendered by a fragment
//! shader that reads a Wang map through the tile mapping. The tests prove each against the CPU
//! library on Mesa's lavapipe (software Vulkan).
//!
//! Fields run on their specialised modules ([`Gpu::specialised`], [`Gpu::specialised_render`]),
//! what `wangnoise shader` exports: every parameter a constant, so each compiles in a fraction
//! of a second. The hash kernel reads its mapping and addressing from a storage buffer (the
//! *blob*, see `wangnoise_shaders::blob`) through the interpreter's loaders
//! (`shaders/interpret.wgsl`), so one pipeline tests every mapping.
//!
//! Modules: `compute` (the hash kernel), `render` (the plane's fragment pipelines and the map
//! textures), `custom` (a user's shader around an exported include), `specialised` (one field's
//! specialised modules); this file holds the device and buffers.

mod compute;
mod custom;
mod render;
mod specialised;
mod volume;

pub use compute::HashMode;
use compute::{Compute, Job};
pub use render::{downsample, Filter, Fragment, View};
pub use specialised::{Specialised, SpecialisedRender};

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

/// A device with the library's pipelines (compiled on first use).
pub struct Gpu {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    filterable_f32: bool,
    compute: OnceLock<Compute>,
}

pub(crate) const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::R32Float;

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
        Ok(Gpu { device, queue, info, filterable_f32, compute: OnceLock::new() })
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

    pub(crate) fn shader(&self, label: &str, src: String) -> wgpu::ShaderModule {
        self.device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(src.into()),
        })
    }

    pub(crate) fn storage(&self, label: &str, words: &[u32]) -> wgpu::Buffer {
        let data: &[u32] = if words.is_empty() { &[0] } else { words };
        self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(data),
            usage: wgpu::BufferUsages::STORAGE,
        })
    }

    pub(crate) fn read_back(&self, mut enc: wgpu::CommandEncoder, src: &wgpu::Buffer, size: u64) -> Vec<u32> {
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

    pub(crate) fn map_read(&self, staging: &wgpu::Buffer) -> Vec<u32> {
        let slice = staging.slice(..);
        slice.map_async(wgpu::MapMode::Read, |r| r.expect("map the read-back buffer"));
        self.device.poll(wgpu::PollType::wait_indefinitely()).expect("GPU poll");
        let view = slice.get_mapped_range().expect("mapped range");
        let words = bytemuck::cast_slice::<u8, u32>(&view).to_vec();
        drop(view);
        staging.unmap();
        words
    }

    /// Median wall time of submitting what `encode` records and waiting for it, over `runs`
    /// runs after `warmup`.
    pub(crate) fn median_submit(&self, warmup: u32, runs: u32, encode: impl Fn() -> wgpu::CommandEncoder) -> Duration {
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
}
