//! The specialised path on the device: a field's own compute module (what `wangnoise shader`
//! exports, `wangnoise_shaders::specialise`: every parameter a constant, tables from an R32Uint
//! texture at `@group(0) @binding(0)`), with the runner's point and region kernels, and its
//! render module. The tests prove them against the CPU; the benchmark times their compile.

use crate::{Fragment, Gpu, Job, View};
use std::time::{Duration, Instant};
use wangnoise_shaders::specialise::{specialise, table_texels, Tables, TABLE_WIDTH};
use wangnoise_shaders::{specialised_compute_module, specialised_render_module, GpuProgram, Uses};
use wgpu::util::DeviceExt;

/// One field's specialised render module (its pipelines made on first use) and table texture.
pub struct SpecialisedRender {
    render: crate::render::Render,
    tables: wgpu::TextureView,
}

/// One field's specialised kernels and table texture.
pub struct Specialised {
    layout: wgpu::BindGroupLayout,
    points: wgpu::ComputePipeline,
    region: wgpu::ComputePipeline,
    tables: Option<wgpu::TextureView>,
    /// Wall time of creating the shader module and both pipelines (the driver's compile).
    pub compile: Duration,
}

impl Gpu {
    /// Compiles the specialised kernels of `program` and uploads its tables.
    pub fn specialised(&self, program: &GpuProgram) -> Specialised {
        let t0 = Instant::now();
        let src = specialised_compute_module(
            &specialise(program, Tables::Texture { group: 0, binding: 0 }),
            Uses::of(program),
        );
        let module = self.shader("wangnoise specialised kernels", src);
        let has_tables = !program.tables.is_empty();
        let buffer = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer { ty, has_dynamic_offset: false, min_binding_size: None },
            count: None,
        };
        let mut entries = vec![
            buffer(1, wgpu::BufferBindingType::Uniform),
            buffer(2, wgpu::BufferBindingType::Storage { read_only: true }),
            buffer(3, wgpu::BufferBindingType::Storage { read_only: false }),
        ];
        if has_tables {
            entries.push(wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::COMPUTE,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Uint,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            });
        }
        let layout = self.device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("specialised"),
            entries: &entries,
        });
        let pipeline_layout = self.device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("specialised"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = |entry| {
            self.device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: Some(&pipeline_layout),
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let points = pipeline("wn_points_main");
        let region = pipeline("wn_region_main");
        let compile = t0.elapsed();
        let tables = has_tables.then(|| self.table_texture(program));
        Specialised { layout, points, region, tables, compile }
    }

    /// The program's tables as the R32Uint texture an export reads.
    pub(crate) fn table_texture(&self, program: &GpuProgram) -> wgpu::TextureView {
        let (texels, rows) = table_texels(program);
        let tex = self.device.create_texture_with_data(
            &self.queue,
            &wgpu::TextureDescriptor {
                label: Some("tables"),
                size: wgpu::Extent3d { width: TABLE_WIDTH, height: rows, depth_or_array_layers: 1 },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::R32Uint,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            },
            wgpu::util::TextureDataOrder::LayerMajor,
            bytemuck::cast_slice(&texels),
        );
        tex.create_view(&Default::default())
    }

    fn specialised_bindings(
        &self,
        s: &Specialised,
        job: Job,
        input: &[u32],
        out_bytes: u64,
    ) -> (wgpu::Buffer, wgpu::BindGroup) {
        let input_buf = self.storage("input", input);
        let job_buf = self.device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("job"),
            contents: bytemuck::bytes_of(&job),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let out = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("output"),
            size: out_bytes,
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
            mapped_at_creation: false,
        });
        let mut entries = vec![
            wgpu::BindGroupEntry { binding: 1, resource: job_buf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 2, resource: input_buf.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 3, resource: out.as_entire_binding() },
        ];
        if let Some(t) = &s.tables {
            entries.push(wgpu::BindGroupEntry { binding: 0, resource: wgpu::BindingResource::TextureView(t) });
        }
        let bind = self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &s.layout,
            entries: &entries,
        });
        (out, bind)
    }

    /// The specialised field at points in plane pixel coordinates (`wn_noise`).
    pub fn points_specialised(&self, s: &Specialised, points: &[[f32; 2]]) -> Vec<f32> {
        let (groups, stride) = Self::linear_groups(points.len());
        let job = Job::points(points.len(), stride);
        let flat: Vec<u32> = points.iter().flat_map(|p| [p[0].to_bits(), p[1].to_bits()]).collect();
        let size = (points.len().max(1) * 4) as u64;
        let (out, bind) = self.specialised_bindings(s, job, &flat, size);
        let enc = self.dispatch(&s.points, &bind, groups);
        self.read_back(enc, &out, size).iter().take(points.len()).map(|&w| f32::from_bits(w)).collect()
    }

    /// `width x height` pixels of the specialised field from top-left pixel `(x0, y0)`.
    pub fn region_specialised(&self, s: &Specialised, x0: i32, y0: i32, width: u32, height: u32) -> Vec<f32> {
        let job = Job::region(width, height, [x0, y0]);
        let n = (width * height) as usize;
        let size = (n.max(1) * 4) as u64;
        let (out, bind) = self.specialised_bindings(s, job, &[], size);
        let enc = self.dispatch(&s.region, &bind, [width.div_ceil(8), height.div_ceil(8)]);
        self.read_back(enc, &out, size).iter().take(n).map(|&w| f32::from_bits(w)).collect()
    }

    /// Median wall time of one dispatch of the specialised region kernel.
    pub fn time_region_specialised(
        &self,
        s: &Specialised,
        width: u32,
        height: u32,
        warmup: u32,
        runs: u32,
    ) -> Duration {
        let job = Job::region(width, height, [0, 0]);
        let (_out, bind) = self.specialised_bindings(s, job, &[0], (width * height * 4) as u64);
        let groups = [width.div_ceil(8), height.div_ceil(8)];
        self.median_submit(warmup, runs, || self.dispatch(&s.region, &bind, groups))
    }

    /// The specialised render module of `program` (tables at binding 0), compiled, with its
    /// table texture: what an exported render shader runs.
    pub fn specialised_render(&self, program: &GpuProgram) -> SpecialisedRender {
        let src = specialised_render_module(
            &specialise(program, Tables::Texture { group: 0, binding: 0 }),
            Uses::of(program),
        );
        let tables = wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Uint,
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        };
        // Always bound (one row of zeros without tables): the layout has the binding.
        SpecialisedRender { render: self.render_state(src, tables), tables: self.table_texture(program) }
    }

    /// Renders `frag` over a specialised render module into a `view.width x view.height`
    /// R32Float target and reads it back; `map` is the texture the Wang and plain fragments read
    /// (`map_side` pixels high), `scale_y` plane pixels per target pixel down (0: the view's
    /// `scale`; anisotropic views of `Fragment::WangMips`).
    pub fn render_plane_specialised(
        &self,
        s: &SpecialisedRender,
        frag: Fragment,
        map: &wgpu::Texture,
        map_side: u32,
        view: &View,
        scale_y: f32,
    ) -> Vec<f32> {
        let pipeline = self.pipeline_of(&s.render, frag);
        let tables = wgpu::BindingResource::TextureView(&s.tables);
        let (target, bind) = self.render_setup_with(&s.render, tables, map, map_side, view, scale_y);
        self.read_target(self.encode_render_with(pipeline, &target, &bind, 1), &target, view)
    }

    /// A render of `frag` over the specialised module of `program`: the wall time of compiling
    /// its pipeline, and the median frame of `runs` after `warmup`.
    #[allow(clippy::too_many_arguments)]
    pub fn time_render_specialised(
        &self,
        program: &GpuProgram,
        frag: Fragment,
        map: &wgpu::Texture,
        map_side: u32,
        view: &View,
        warmup: u32,
        runs: u32,
    ) -> (Duration, Duration) {
        let t = Instant::now();
        let s = self.specialised_render(program);
        let pipeline = self.pipeline_of(&s.render, frag);
        let compile = t.elapsed();
        let tables = wgpu::BindingResource::TextureView(&s.tables);
        let (target, bind) = self.render_setup_with(&s.render, tables, map, map_side, view, 0.0);
        (compile, self.median_submit(warmup, runs, || self.encode_render_with(pipeline, &target, &bind, 1)))
    }
}
