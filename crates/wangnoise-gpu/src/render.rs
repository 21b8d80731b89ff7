//! The render module: the plane drawn by fragment shaders that read a Wang map (or its mip
//! chain) through the tile mapping, and the map textures they read.

use super::*;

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
    /// Direct evaluation of the data module's field per fragment.
    Noise,
    /// The plane through the tile-aware chain sampler (`wn_texture_sample_mips_grad`) with the
    /// view's exact derivatives (`View::scale_y` for anisotropic views).
    WangMips,
    /// The plain texture repeated, with explicit derivatives (`textureSampleGrad`).
    PlainGrad,
    /// `samples` reads per fragment through the Wang sampler and one tile block
    /// (`wn_tile_block`, `wn_texture_sample_grad_block`): the same texels as `WangMulti`.
    WangMultiBlock,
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
            Fragment::WangMultiBlock => "wn_wang_multi_block_fs",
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
    /// `Fragment::WangMips`); set with [`Gpu::render_plane_specialised`].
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
pub(crate) struct ViewUniform {
    pub(crate) origin: [f32; 2],
    pub(crate) scale: f32,
    pub(crate) inv_side: f32,
    pub(crate) samples: u32,
    pub(crate) pad: [u32; 3],
}

/// The render module; each fragment's pipeline is compiled on first use.
pub(crate) struct Render {
    pub(crate) layout: wgpu::BindGroupLayout,
    pub(crate) pipeline_layout: wgpu::PipelineLayout,
    pub(crate) module: wgpu::ShaderModule,
    pub(crate) pipelines: [OnceLock<wgpu::RenderPipeline>; 8],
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
    /// A render module and its layout: binding 0 (a specialised module's tables)
    /// of type `data`, the view, the map and its sampler.
    pub(crate) fn render_state(&self, src: String, data: wgpu::BindingType) -> Render {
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

    /// A single-channel `width x height` map (tile variants: `V` copies side by side) as an
    /// R32Float texture of one level.
    pub fn map_texture_rect(&self, map: &[f32], width: u32, height: u32) -> wgpu::Texture {
        let tex = self.map_texture_desc(width, height, 1);
        self.write_level(&tex, 0, map, width, height);
        tex
    }

    fn write_level(&self, tex: &wgpu::Texture, level: u32, data: &[f32], width: u32, height: u32) {
        self.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: tex,
                mip_level: level,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            bytemuck::cast_slice(data),
            wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(width * 4), rows_per_image: Some(height) },
            wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
        );
    }

    fn map_texture_desc(&self, width: u32, height: u32, levels: u32) -> wgpu::Texture {
        self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("wang map"),
            size: wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
            mip_level_count: levels,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        })
    }

    /// A single-channel map as an R32Float texture with `levels` mip levels (level 0 is `map`,
    /// each further level the 2x2 box average of the one before).
    pub fn map_texture(&self, map: &[f32], side: u32, levels: u32) -> wgpu::Texture {
        let tex = self.map_texture_desc(side, side, levels);
        let mut level = map.to_vec();
        let mut s = side;
        for l in 0..levels {
            self.write_level(&tex, l, &level, s, s);
            if l + 1 < levels {
                level = downsample(&level, s as usize);
                s /= 2;
            }
        }
        tex
    }

    /// A single-channel chain as an R32Float texture with its levels as given (`levels[l]` of
    /// `width >> l` by `side >> l` texels, `width` the map's `V K^2 S` with tile variants:
    /// `wangnoise::raster::MipChain::levels`).
    pub fn chain_texture(&self, levels: &[Vec<f32>], width: u32, side: u32) -> wgpu::Texture {
        let tex = self.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("wang chain"),
            size: wgpu::Extent3d { width, height: side, depth_or_array_layers: 1 },
            mip_level_count: levels.len() as u32,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::R32Float,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (l, level) in levels.iter().enumerate() {
            let (w, s) = (width >> l, side >> l);
            assert_eq!(level.len(), (w * s) as usize, "level {l}");
            self.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &tex,
                    mip_level: l as u32,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                bytemuck::cast_slice(level),
                wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(w * 4), rows_per_image: Some(s) },
                wgpu::Extent3d { width: w, height: s, depth_or_array_layers: 1 },
            );
        }
        tex
    }

    /// The target and bind group of a render of `r` with `data` at binding 0.
    pub(crate) fn render_setup_with(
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
    pub(crate) fn target(&self, view: &View) -> wgpu::Texture {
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
    pub(crate) fn clear_pass<'e>(enc: &'e mut wgpu::CommandEncoder, tv: &wgpu::TextureView) -> wgpu::RenderPass<'e> {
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

    pub(crate) fn pipeline_of<'a>(&self, r: &'a Render, f: Fragment) -> &'a wgpu::RenderPipeline {
        r.pipelines[f as usize]
            .get_or_init(|| self.render_pipeline(&r.pipeline_layout, &r.module, "wn_fullscreen_vs", f.entry()))
    }

    /// A render pipeline into the R32Float target, no vertex buffers.
    pub(crate) fn render_pipeline(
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

    pub(crate) fn encode_render_with(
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

    pub(crate) fn read_target(&self, mut enc: wgpu::CommandEncoder, target: &wgpu::Texture, view: &View) -> Vec<f32> {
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
}
