//! `generate` into engine textures: a map's mip chain as KTX2 or DDS with its sidecar.

use crate::output::create_parent;
use crate::CliError;
use clap::builder::PossibleValuesParser;
use clap::Args;
use std::path::{Path, PathBuf};
use wangnoise::field::TilingSpec;
use wangnoise::raster::{mip_level_count, mips::chain_samples, MipChain};
use wangnoise_io::engine::{texture_bytes, write_texture_map, Container, TextureFormat, TEXTURE_FORMAT_NAMES};
use wangnoise_io::{Sidecar, ValueRange};

#[derive(Debug, Args, Clone)]
pub struct MipArgs {
    /// Write the whole mip chain (box filter, down to one texel a tile; docs/design.md, "Mip
    /// chains") into a .ktx2 or .dds output.
    #[arg(long)]
    pub mips: bool,
    /// With --mips: how many levels (1 to trailing_zeros(tile size) + 1; default all).
    #[arg(long, value_name = "N", requires = "mips")]
    pub mip_levels: Option<u32>,
    /// Texel format of a .ktx2/.dds output: r16, r32f, rgba8 (uncompressed), bc4 (grey),
    /// bc6h (non-negative floats), bc7 (RGB). Default r16 for grey maps, rgba8 for RGB.
    #[arg(long, value_name = "FORMAT", value_parser = PossibleValuesParser::new(TEXTURE_FORMAT_NAMES))]
    pub texture_format: Option<String>,
}

/// Whether `path` is an engine texture (.ktx2, .dds).
pub fn is_texture(path: &Path) -> bool {
    Container::from_path(path).is_some()
}

/// The image format a map is rendered for: raw float32 (`Npy`) for a texture output, which
/// takes `--texture-format` instead of `--format`; else the output's own format.
pub fn image_format(output: &Path, format: Option<wangnoise_io::Format>) -> Result<wangnoise_io::Format, CliError> {
    if !is_texture(output) {
        return crate::output::format_for(output, format);
    }
    wangnoise_io::check_output(output)?;
    if let Some(f) = format {
        return Err(CliError(format!(
            "--format {} with output {}: a .ktx2/.dds output takes --texture-format",
            f.name(),
            output.display()
        )));
    }
    Ok(wangnoise_io::Format::Npy)
}

/// What a texture request writes, checked before any work: the level count and format.
pub struct Plan {
    pub levels: u32,
    pub format: TextureFormat,
}

/// Refuse bad combinations and requests over the memory limit before rendering.
pub fn plan(a: &MipArgs, output: &Path, tiling: &TilingSpec, channels: usize, limit: u64) -> Result<Plan, CliError> {
    let texture = is_texture(output);
    if !texture && (a.mips || a.texture_format.is_some()) {
        return Err(CliError(format!(
            "{} with output {}: a mip chain or texture format needs a .ktx2 or .dds output (the containers that hold a chain)",
            if a.mips { "--mips" } else { "--texture-format" },
            output.display()
        )));
    }
    let most = mip_level_count(tiling.tile_size);
    let levels = if a.mips { a.mip_levels.unwrap_or(most) } else { 1 };
    if levels == 0 || levels > most {
        return Err(CliError(format!(
            "--mip-levels {levels}: accepted 1 to {most} for tile size {} (a level keeps a whole number of texels a tile)",
            tiling.tile_size
        )));
    }
    let format = match &a.texture_format {
        Some(n) => TextureFormat::from_name(n)?,
        None => TextureFormat::default_for(channels),
    };
    // V K^2 S x K^2 S: tile variants' copies side by side (square without).
    let (width, side) = (tiling.map_width(), tiling.map_side());
    // The rendered map, its chain in f32, and three copies of the encoded levels while the
    // file is built (the levels, the container library's own copy, the file's bytes).
    let chain = chain_samples(width, side, channels as u64, levels).saturating_mul(4);
    let encoded = texture_bytes(width, side, levels, format).saturating_mul(3);
    let bytes =
        width.saturating_mul(side).saturating_mul(channels as u64 * 4).saturating_add(chain).saturating_add(encoded);
    // (An image output is estimated by its own writer's check, not as a texture.)
    if texture && bytes > limit {
        let what = format!("a Wang map of {width}x{side} pixels with {levels} mip level(s) as {}", format.name());
        return Err(wangnoise::Error::TooLarge { what, bytes, limit }.into());
    }
    Ok(Plan { levels, format })
}

/// Build the chain of `data` and write it with `sidecar` (whose `value.encoding` is replaced
/// by the texture's).
pub fn write(
    path: &Path,
    data: Vec<f32>,
    channels: usize,
    tiling: &TilingSpec,
    sidecar: &Sidecar,
    range: ValueRange,
    plan: &Plan,
) -> Result<PathBuf, CliError> {
    let chain = MipChain::new(data, channels, tiling, Some(plan.levels))?;
    create_parent(path)?;
    write_texture_map(path, chain.levels(), channels, sidecar, plan.format, range)?;
    Ok(wangnoise_io::sidecar_path_for(path))
}
