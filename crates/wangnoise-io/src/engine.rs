//! Engine texture files (feature `engine`): a map's mip chain in a KTX2 container (written by
//! `ktx2.rs`, checked against Khronos' libktx in the tests) or a DDS file (ddsfile), uncompressed or block-compressed (Intel's ISPC
//! texture compressor), with the sidecar beside it (docs/formats.md, "Engine textures").

use std::io::Write;
use std::path::Path;

use rayon::prelude::*;
use serde_json::{json, Value};

use crate::atomic::{dir_of, DirLock, Staged};
use crate::error::{IoError, Result};
use crate::map::sidecar_path_for;
use crate::sidecar::Sidecar;
use crate::value::ValueRange;

/// Containers that hold a whole chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Container {
    Ktx2,
    Dds,
}

impl Container {
    pub fn name(self) -> &'static str {
        match self {
            Container::Ktx2 => "ktx2",
            Container::Dds => "dds",
        }
    }
    pub fn from_path(path: &Path) -> Option<Container> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("ktx2") => Some(Container::Ktx2),
            Some("dds") => Some(Container::Dds),
            _ => None,
        }
    }
}

/// Texel formats of engine textures. Values in UNORM formats are the sidecar's value range
/// mapped to [0, 1] (as PNG); float formats hold the raw values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TextureFormat {
    /// 16-bit UNORM grey (`VK_FORMAT_R16_UNORM`, `DXGI_FORMAT_R16_UNORM`).
    R16,
    /// 32-bit float grey, raw values (`R32_SFLOAT`, `R32_FLOAT`).
    R32f,
    /// 8-bit UNORM RGBA (RGB maps, alpha 1; grey replicated).
    Rgba8,
    /// BC4 UNORM: grey in 4x4 blocks of two 8-bit endpoints and 3-bit indices (0.5 byte a texel).
    Bc4,
    /// BC6H unsigned float: RGB half floats in 4x4 blocks (1 byte a texel); raw values, which
    /// must be non-negative (Worley distances), grey replicated.
    Bc6h,
    /// BC7 UNORM: RGB(A) 8-bit in 4x4 blocks (1 byte a texel).
    Bc7,
}

/// The names `--texture-format` accepts and the sidecar records.
pub const TEXTURE_FORMAT_NAMES: &[&str] = &["r16", "r32f", "rgba8", "bc4", "bc6h", "bc7"];

impl TextureFormat {
    pub fn name(self) -> &'static str {
        match self {
            TextureFormat::R16 => "r16",
            TextureFormat::R32f => "r32f",
            TextureFormat::Rgba8 => "rgba8",
            TextureFormat::Bc4 => "bc4",
            TextureFormat::Bc6h => "bc6h",
            TextureFormat::Bc7 => "bc7",
        }
    }
    pub fn from_name(name: &str) -> Result<TextureFormat> {
        Ok(match name {
            "r16" => TextureFormat::R16,
            "r32f" => TextureFormat::R32f,
            "rgba8" => TextureFormat::Rgba8,
            "bc4" => TextureFormat::Bc4,
            "bc6h" => TextureFormat::Bc6h,
            "bc7" => TextureFormat::Bc7,
            _ => return Err(IoError::invalid("texture format", format!("{name:?}"), TEXTURE_FORMAT_NAMES.join(", "))),
        })
    }
    /// The default for a map of `channels` channels: R16 for grey, RGBA8 for RGB.
    pub fn default_for(channels: usize) -> TextureFormat {
        if channels == 1 {
            TextureFormat::R16
        } else {
            TextureFormat::Rgba8
        }
    }
    /// The sidecar's `value.encoding` of a texture in this format.
    pub fn encoding(self) -> &'static str {
        match self {
            TextureFormat::R16 => "r16-unorm",
            TextureFormat::R32f => "r32-float",
            TextureFormat::Rgba8 => "rgba8-unorm",
            TextureFormat::Bc4 => "bc4-unorm",
            TextureFormat::Bc6h => "bc6h-ufloat",
            TextureFormat::Bc7 => "bc7-unorm",
        }
    }
    pub fn vk_format(self) -> u32 {
        match self {
            TextureFormat::R16 => 70,
            TextureFormat::R32f => 100,
            TextureFormat::Rgba8 => 37,
            TextureFormat::Bc4 => 139,
            TextureFormat::Bc6h => 143,
            TextureFormat::Bc7 => 145,
        }
    }
    pub fn dxgi_format(self) -> u32 {
        match self {
            TextureFormat::R16 => 56,
            TextureFormat::R32f => 41,
            TextureFormat::Rgba8 => 28,
            TextureFormat::Bc4 => 80,
            TextureFormat::Bc6h => 95,
            TextureFormat::Bc7 => 98,
        }
    }
    fn dds_format(self) -> ddsfile::DxgiFormat {
        use ddsfile::DxgiFormat as D;
        match self {
            TextureFormat::R16 => D::R16_UNorm,
            TextureFormat::R32f => D::R32_Float,
            TextureFormat::Rgba8 => D::R8G8B8A8_UNorm,
            TextureFormat::Bc4 => D::BC4_UNorm,
            TextureFormat::Bc6h => D::BC6H_UF16,
            TextureFormat::Bc7 => D::BC7_UNorm,
        }
    }
    pub fn block_compressed(self) -> bool {
        matches!(self, TextureFormat::Bc4 | TextureFormat::Bc6h | TextureFormat::Bc7)
    }
    /// Bytes of a `width x height` level.
    pub fn level_bytes(self, width: u64, height: u64) -> u64 {
        let blocks = width.div_ceil(4).saturating_mul(height.div_ceil(4));
        let texels = width.saturating_mul(height);
        match self {
            TextureFormat::R16 => texels.saturating_mul(2),
            TextureFormat::R32f | TextureFormat::Rgba8 => texels.saturating_mul(4),
            TextureFormat::Bc4 => blocks * 8,
            TextureFormat::Bc6h | TextureFormat::Bc7 => blocks * 16,
        }
    }
    /// Which channel counts the format holds.
    fn check_channels(self, channels: usize) -> Result<()> {
        let ok = match self {
            TextureFormat::R16 | TextureFormat::R32f | TextureFormat::Bc4 | TextureFormat::Bc6h => channels == 1,
            TextureFormat::Rgba8 => channels == 1 || channels == 3,
            TextureFormat::Bc7 => channels == 3 || channels == 1,
        };
        if ok {
            return Ok(());
        }
        Err(IoError::invalid(
            "texture format",
            self.name(),
            format!(
                "for a map of {channels} channel(s) one of: {}",
                if channels == 3 { "rgba8, bc7" } else { "r16, r32f, rgba8, bc4, bc6h, bc7" }
            ),
        ))
    }
}

/// The encoded bytes of every level of a chain (`levels[l]` is `width >> l` by `height >> l`
/// texels: a map with tile variants is `V` times as wide as high; `channels` interleaved), in
/// `format`. UNORM formats map `range` to [0, 1]; BC6H refuses
/// negative values. Levels are compressed in parallel strips of block rows; the bytes do not
/// depend on the thread count.
pub fn encode_levels(
    levels: &[Vec<f32>],
    width: usize,
    height: usize,
    channels: usize,
    format: TextureFormat,
    range: ValueRange,
) -> Result<Vec<Vec<u8>>> {
    format.check_channels(channels)?;
    if format == TextureFormat::Bc6h {
        if let Some(v) = levels[0].iter().copied().find(|v| !(*v >= 0.0)) {
            return Err(IoError::invalid(
                "texture format",
                "bc6h",
                format!("BC6H (unsigned float) holds values of 0 or more; this map has {v}: use r32f, r16 or bc4"),
            ));
        }
    }
    levels
        .iter()
        .enumerate()
        .map(|(l, data)| {
            let (w, h) = (width >> l, height >> l);
            if w == 0 || h == 0 || data.len() != w * h * channels {
                return Err(IoError::invalid(
                    "mip level length",
                    data.len(),
                    format!("{w}x{h}x{channels} (none of them 0) for level {l} of a {width}x{height} map"),
                ));
            }
            Ok(encode_level(data, w, h, channels, format, range))
        })
        .collect()
}

fn rgba8_texel(px: &[f32], range: ValueRange) -> [u8; 4] {
    let q = |v: f32| range.quantise(v, 255) as u8;
    if px.len() == 1 {
        let g = q(px[0]);
        [g, g, g, 255]
    } else {
        [q(px[0]), q(px[1]), q(px[2]), 255]
    }
}

/// `w x h` texels, padded by edge replication to whole 4x4 blocks, as rows of `bpt`-byte
/// texels built by `texel`, compressed strip by strip (4 rows) in parallel by `compress`.
fn compress_blocks<F, C>((w, h): (usize, usize), bpt: usize, block_bytes: usize, texel: F, compress: C) -> Vec<u8>
where
    F: Fn(usize, usize, &mut [u8]) + Sync,
    C: Fn(&[u8], u32, u32, &mut [u8]) + Sync,
{
    let padded = w.div_ceil(4) * 4;
    let strips = h.div_ceil(4);
    let strip_out = (padded / 4) * block_bytes;
    let mut out = vec![0u8; strips * strip_out];
    out.par_chunks_mut(strip_out).enumerate().for_each(|(k, dst)| {
        let mut rows = vec![0u8; 4 * padded * bpt];
        for r in 0..4 {
            let y = (4 * k + r).min(h - 1);
            for x in 0..padded {
                let o = (r * padded + x) * bpt;
                texel(x.min(w - 1), y, &mut rows[o..o + bpt]);
            }
        }
        compress(&rows, padded as u32, (padded * bpt) as u32, dst);
    });
    out
}

fn encode_level(
    data: &[f32],
    w: usize,
    h: usize,
    channels: usize,
    format: TextureFormat,
    range: ValueRange,
) -> Vec<u8> {
    let px = |x: usize, y: usize| &data[(y * w + x) * channels..(y * w + x + 1) * channels];
    match format {
        TextureFormat::R16 => data.iter().flat_map(|&v| (range.quantise(v, 65535) as u16).to_le_bytes()).collect(),
        TextureFormat::R32f => data.iter().flat_map(|v| v.to_le_bytes()).collect(),
        TextureFormat::Rgba8 => (0..w * h).flat_map(|i| rgba8_texel(px(i % w, i / w), range)).collect(),
        TextureFormat::Bc4 => compress_blocks(
            (w, h),
            1,
            8,
            |x, y, t| t[0] = range.quantise(px(x, y)[0], 255) as u8,
            |rows, w, stride, dst| {
                let surface = intel_tex_2::RSurface { data: rows, width: w, height: 4, stride };
                intel_tex_2::bc4::compress_blocks_into(&surface, dst);
            },
        ),
        TextureFormat::Bc7 => compress_blocks(
            (w, h),
            4,
            16,
            |x, y, t| t.copy_from_slice(&rgba8_texel(px(x, y), range)),
            |rows, w, stride, dst| {
                let surface = intel_tex_2::RgbaSurface { data: rows, width: w, height: 4, stride };
                intel_tex_2::bc7::compress_blocks_into(&intel_tex_2::bc7::opaque_basic_settings(), &surface, dst);
            },
        ),
        TextureFormat::Bc6h => compress_blocks(
            (w, h),
            8,
            16,
            |x, y, t| {
                let h = half::f16::from_f32(px(x, y)[0]).to_bits().to_le_bytes();
                let one = half::f16::ONE.to_bits().to_le_bytes();
                t[0..2].copy_from_slice(&h);
                t[2..4].copy_from_slice(&h);
                t[4..6].copy_from_slice(&h);
                t[6..8].copy_from_slice(&one);
            },
            |rows, w, stride, dst| {
                let surface = intel_tex_2::RgbaSurface { data: rows, width: w, height: 4, stride };
                intel_tex_2::bc6h::compress_blocks_into(&intel_tex_2::bc6h::basic_settings(), &surface, dst);
            },
        ),
    }
}

pub use crate::ktx2::{ktx2_bytes, ktx2_volume_bytes, read_ktx2_volume};

/// A DDS file (DX10 header) of the encoded levels of a `width x height` texture, written by
/// ddsfile.
pub fn dds_bytes(levels: &[Vec<u8>], width: u32, height: u32, format: TextureFormat) -> Result<Vec<u8>> {
    let params = ddsfile::NewDxgiParams {
        height,
        width,
        depth: None,
        format: format.dds_format(),
        mipmap_levels: Some(levels.len() as u32),
        array_layers: None,
        caps2: None,
        is_cubemap: false,
        resource_dimension: ddsfile::D3D10ResourceDimension::Texture2D,
        alpha_mode: ddsfile::AlphaMode::Unknown,
    };
    let mut dds = ddsfile::Dds::new_dxgi(params)
        .map_err(|e| IoError::invalid("DDS texture", format.name(), format!("ddsfile refused it: {e}")))?;
    let all: Vec<u8> = levels.concat();
    if all.len() != dds.data.len() {
        return Err(IoError::invalid("DDS data size", all.len(), format!("ddsfile expects {} bytes", dds.data.len())));
    }
    dds.data = all;
    let mut out = Vec::new();
    dds.write(&mut out).map_err(|e| IoError::invalid("DDS texture", format.name(), format!("ddsfile: {e}")))?;
    Ok(out)
}

/// Write a chain as an engine texture at `path` (`.ktx2` or `.dds`) and the sidecar beside
/// it, as a pair (map.rs's promise: both complete before either is renamed into place). The
/// sidecar gets `image`, `channels`, `value.encoding` (the texel format's), `mips` and
/// `texture`.
pub fn write_texture_map(
    path: impl AsRef<Path>,
    levels: &[Vec<f32>],
    channels: usize,
    sidecar: &Sidecar,
    format: TextureFormat,
    range: ValueRange,
) -> Result<()> {
    let path = path.as_ref();
    let container = Container::from_path(path).ok_or_else(|| {
        IoError::invalid(
            "texture path",
            path.display(),
            "a file ending in .ktx2 or .dds (the containers that hold a chain)",
        )
    })?;
    // The sidecar's size: `V K^2 S x K^2 S` with tile variants, square without.
    let (width, height) = (sidecar.width, sidecar.height);
    if levels.is_empty() || levels[0].len() != width as usize * height as usize * channels {
        return Err(IoError::invalid(
            "mip chain",
            levels.first().map_or(0, Vec::len),
            format!("level 0 of {width}x{height}x{channels} samples (the sidecar's width x height)"),
        ));
    }
    let encoded = encode_levels(levels, width as usize, height as usize, channels, format, range)?;
    let bytes = match container {
        Container::Ktx2 => ktx2_bytes(&encoded, width, height, format)?,
        Container::Dds => dds_bytes(&encoded, width, height, format)?,
    };
    let mut sidecar = sidecar.clone();
    sidecar.value.encoding = format.encoding().into();
    sidecar.value.min = range.min();
    sidecar.value.max = range.max();
    sidecar.extra.insert("channels".into(), Value::from(channels as u64));
    sidecar.extra.insert("mips".into(), json!({"levels": levels.len(), "filter": "box"}));
    sidecar.extra.insert(
        "texture".into(),
        json!({
            "container": container.name(),
            "format": format.name(),
            "vk_format": format.vk_format(),
            "dxgi_format": format.dxgi_format(),
        }),
    );
    sidecar.image = path.file_name().and_then(|n| n.to_str()).map(String::from);
    sidecar.validate()?;
    let json = sidecar.to_json_string()?;
    let json_path = sidecar_path_for(path);
    let staged_image = Staged::write(path, |out| out.write_all(&bytes).map_err(|e| IoError::io(path, "write", e)))?;
    let staged_json = Staged::write(&json_path, |out| {
        out.write_all(json.as_bytes()).map_err(|e| IoError::io(&json_path, "write", e))
    })?;
    let _lock = DirLock::exclusive(dir_of(staged_image.target()));
    let image_target = staged_image.target().to_path_buf();
    staged_image.commit()?;
    if let Err(e) = staged_json.commit() {
        let _ = std::fs::remove_file(image_target);
        return Err(e);
    }
    Ok(())
}

/// Bytes of a texture of `levels` levels over a `width x height` map in `format`.
pub fn texture_bytes(width: u64, height: u64, levels: u32, format: TextureFormat) -> u64 {
    (0..levels.min(63)).map(|l| format.level_bytes(width >> l, height >> l)).fold(0u64, |a, b| a.saturating_add(b))
}
