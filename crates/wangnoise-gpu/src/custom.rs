//! A user's own shaders on the library's device: an exported include inside a user's compute
//! shader or material, as an engine would run it (the tests and the benchmarks use these).

use super::*;

/// A user's compute pipeline with its bindings ([`Gpu::run_custom`]).
pub(crate) struct Custom {
    pub(crate) pipeline: wgpu::ComputePipeline,
    pub(crate) bind: wgpu::BindGroup,
    pub(crate) out: wgpu::Buffer,
    pub(crate) size: u64,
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

    pub(crate) fn dispatch3(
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

    pub(crate) fn custom(&self, src: &str, entry: &str, out_words: usize, tables: Option<&GpuProgram>) -> Custom {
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
