//! `wangnoise generate`: a Wang map and its sidecar.

use crate::args::{LimitArgs, NoiseArgs, TilingArgs};
use crate::output::{check_finite, check_memory, check_sidecar_slot, value_range, write_map_files, RangeArg};
use crate::{progress, CliError};
use clap::builder::PossibleValuesParser;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use wangnoise::field::{Addressing, Field, NoiseKind, RenderPath};
use wangnoise::raster::render_map;
use wangnoise_io::Format;

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum PathArg {
    /// Precompute the lattice on the regular pixel grid (identical output, faster).
    Optimized,
    /// Apply the addressing at every lattice lookup of every pixel.
    Default,
}

#[derive(Debug, Args)]
#[command(after_help = "Examples:
  wangnoise generate perlin -o perlin.png                 # 512x512 map, 16 tiles of 128 px
  wangnoise generate olano --colors 3 --tile-size 64 --cell-size 8 -o olano.exr
  wangnoise generate perlin --fractal turbulence --octaves 5 --cell-size 32 -o turb.png --range measured
  wangnoise generate --recipe marble -o marble.png   # an RGB map composed of several noises
  wangnoise generate perlin --mips -o perlin-mips.ktx2   # KTX2 with the whole mip chain (R16)
  wangnoise generate perlin --mips --texture-format bc4 -o perlin-bc4.dds")]
pub struct GenerateArgs {
    /// The noise (parameters: see "Noise parameters" below).
    #[arg(value_parser = PossibleValuesParser::new(NoiseKind::NAMES), required_unless_present = "recipe")]
    pub noise: Option<String>,
    /// Compose the map from a recipe instead of one noise: a built-in one by name (marble,
    /// bricks, cobblestone) or a TOML file (docs/recipes.md). The recipe fixes the noises,
    /// colors and tile size.
    #[arg(long, value_name = "NAME|FILE", conflicts_with_all = ["noise", "colors", "tile_size", "band"])]
    pub recipe: Option<PathBuf>,
    #[command(flatten)]
    pub noise_args: NoiseArgs,
    #[command(flatten)]
    pub tiling: TilingArgs,
    /// Output image (.png, .exr, .npy) or engine texture (.ktx2, .dds); the sidecar goes beside
    /// it as .json.
    #[arg(short, long, default_value = "map.png")]
    pub output: PathBuf,
    /// Image format (default: from the extension; .png is 16-bit).
    #[arg(long)]
    pub format: Option<Format>,
    /// PNG value range.
    #[arg(long, value_enum, default_value_t = RangeArg::Nominal)]
    pub range: RangeArg,
    /// Which implementation fills the map (both give identical output).
    #[arg(long, value_enum, default_value_t = PathArg::Optimized)]
    pub path: PathArg,
    #[command(flatten)]
    pub mip: crate::texture::MipArgs,
    #[command(flatten)]
    pub limit: LimitArgs,
    /// Write the map even where its sidecar's place holds another map's sidecar (whose image
    /// is then left without one) or a JSON file that is not a sidecar.
    #[arg(long)]
    pub force: bool,
}

pub fn run(a: &GenerateArgs) -> Result<(), CliError> {
    if let Some(recipe) = &a.recipe {
        return crate::recipe::generate(recipe, a);
    }
    let noise = a.noise.as_deref().ok_or_else(|| CliError("generate needs a noise or --recipe NAME|FILE".into()))?;
    let spec = a.noise_args.spec(noise)?;
    let tiling = a.tiling.spec()?;
    let texture = crate::texture::plan(&a.mip, &a.output, &tiling, 1, a.limit.bytes())?;
    let (lo, _) = spec.noise.nominal_range();
    if texture.format == wangnoise_io::engine::TextureFormat::Bc6h && lo < 0.0 {
        // Before any work: the values themselves are checked again when encoded.
        return Err(CliError(format!(
            "--texture-format bc6h holds values of 0 or more (unsigned floats); {noise} reaches {lo}: use r32f, r16 or bc4"
        )));
    }
    let texture_out = crate::texture::is_texture(&a.output);
    let format = crate::texture::image_format(&a.output, a.format)?;
    let note = check_sidecar_slot(&a.output, a.force)?;
    let side = tiling.map_side();
    check_memory("a Wang map", tiling.map_width(), side, 1, format, a.limit.bytes())?;
    let field = Field::new(&spec, &Addressing::WangMap(tiling))?;
    let band = tiling.band.unwrap_or(spec.noise.reach().min_band());
    let bar = progress::rows(side, "generate");
    let tick = |n: u64| bar.inc(n);
    let path = match a.path {
        PathArg::Optimized => RenderPath::Optimized,
        PathArg::Default => RenderPath::Default,
    };
    let data = render_map(&field, &tiling, path, Some(&tick));
    bar.finish_and_clear();
    check_finite(&data, "the map")?;
    let range = value_range(&spec, &data, a.range)?;
    let sidecar = if texture_out {
        let base = crate::output::map_sidecar(&spec, &tiling, band, format, range)?;
        crate::texture::write(&a.output, data, 1, &tiling, &base, range, &texture)?
    } else {
        write_map_files(&a.output, data, &spec, &tiling, band, format, range)?
    };
    if let Some(note) = note {
        eprintln!("{note}");
    }
    say!("wrote {} and {}", a.output.display(), sidecar.display())?;
    Ok(())
}
