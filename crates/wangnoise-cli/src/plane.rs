//! `wangnoise plane`: a region of the infinite plane, read from a map through a tile mapping
//! or evaluated directly with Wang-plane addressing.

use crate::args::{refuse_given, LimitArgs, MappingArgs, NoiseArgs, TilingArgs, TILING_FLAGS};
use crate::output::{
    check_finite, check_memory, create_parent, draw_edges, format_for, grey_rgb, refuse_inputs, spec_from_sidecar,
    value_range, RangeArg,
};
use crate::{progress, CliError};
use clap::builder::PossibleValuesParser;
use clap::Args;
use std::path::{Path, PathBuf};
use wangnoise::field::{Addressing, Field, NoiseKind, RenderPath, TilingSpec};
use wangnoise::raster::mips::reduce_box_rect;
use wangnoise::raster::{mip_level_count, render_region, ChainSampler, MipChain, WangSampler};
use wangnoise::tiling::{Placement, Tile, TileKind};
use wangnoise_io::{write_image, write_png_rgb8, Format, MapImage, ValueRange};

#[derive(Debug, Args)]
#[command(after_help = "Examples:
  wangnoise generate perlin -o perlin.png        # the map that --from reads
  wangnoise plane --from perlin.json --tiles 16x8 -o plane.png
  wangnoise plane --from perlin.json --tiles 16x8 --mapping perm:32 --show-edges -o edges.png
  wangnoise plane perlin --cell-size 16 --tiles 8x8 --origin -100,40 -o direct.exr
  wangnoise plane perlin --tiles 16x16 --chunk 512x512 -o plane.zarr   # Zarr v3, chunk by chunk
  wangnoise plane --from perlin.json --tiles 64x64 --level 3 -o level3.png   # mip level 3 (16 px tiles)")]
pub struct PlaneArgs {
    /// Noise to evaluate directly (parameters: see "Noise parameters" below); omit with --from.
    #[arg(value_parser = PossibleValuesParser::new(NoiseKind::NAMES))]
    pub noise: Option<String>,
    /// Read this map (its .json sidecar or its image) instead of evaluating the noise.
    #[arg(long, conflicts_with = "noise")]
    pub from: Option<PathBuf>,
    #[command(flatten)]
    pub noise_args: NoiseArgs,
    #[command(flatten)]
    pub tiling: TilingArgs,
    #[command(flatten)]
    pub mapping: MappingArgs,
    /// Region size in tiles, WxH.
    #[arg(long, default_value = "8x8")]
    pub tiles: String,
    /// Tile coordinates of the region's top-left tile, TX,TY (may be negative).
    #[arg(long, default_value = "0,0", allow_hyphen_values = true)]
    pub origin: String,
    /// Mip level: the plane's 2x2 box reduction applied L times, tile by tile (tiles of
    /// tile-size / 2^L pixels; docs/design.md, "Mip chains"); 0 to trailing_zeros(tile size).
    #[arg(long, value_name = "L", default_value_t = 0)]
    pub level: u32,
    /// Draw each tile's edge colors over the image (writes an 8-bit RGB PNG).
    #[arg(long)]
    pub show_edges: bool,
    /// Output image (.png, .exr, .npy), or a Zarr v3 store (.zarr), written chunk by chunk.
    #[arg(short, long, default_value = "plane.png")]
    pub output: PathBuf,
    /// Chunk size in pixels, WxH, of a .zarr output [default: 1024x1024].
    #[arg(long)]
    pub chunk: Option<String>,
    #[arg(long)]
    pub format: Option<Format>,
    /// PNG value range (with --from, the map's own range is used).
    #[arg(long, value_enum, default_value_t = RangeArg::Nominal)]
    pub range: RangeArg,
    #[command(flatten)]
    pub limit: LimitArgs,
}

pub(crate) fn parse_pair<T: std::str::FromStr>(
    s: &str,
    sep: char,
    what: &'static str,
    accepted: &str,
) -> Result<(T, T), CliError> {
    let bad = || CliError(format!("invalid {what} '{s}': {accepted}"));
    let (a, b) = s.split_once(sep).ok_or_else(bad)?;
    Ok((a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?))
}

pub fn run(a: &PlaneArgs) -> Result<(), CliError> {
    let (tw, th): (u32, u32) =
        parse_pair(&a.tiles, 'x', "--tiles", "expected WxH, two whole numbers of tiles >= 1, e.g. 16x8")?;
    if tw == 0 || th == 0 {
        return Err(CliError(format!("invalid --tiles '{}': width and height must be at least 1", a.tiles)));
    }
    let (ox, oy): (i32, i32) = parse_pair(
        &a.origin,
        ',',
        "--origin",
        &format!("expected TX,TY, two integers from {} to {}, e.g. -4,2", i32::MIN, i32::MAX),
    )?;
    // Tile indices are 32-bit: the region's last tile must be one too.
    for (o, n, axis) in [(ox, tw, "TX"), (oy, th, "TY")] {
        if o as i64 + n as i64 - 1 > i32::MAX as i64 {
            return Err(CliError(format!(
                "invalid --origin '{}' with --tiles {}: the region's last tile {axis} = {} is past {}, the largest 32-bit tile index",
                a.origin,
                a.tiles,
                o as i64 + n as i64 - 1,
                i32::MAX
            )));
        }
    }
    if crate::plane_zarr::is_zarr(&a.output) {
        return crate::plane_zarr::run(a, (tw, th), (ox, oy));
    }
    if let Some(c) = &a.chunk {
        return Err(CliError(format!(
            "--chunk {c} applies to a Zarr store only; {} is not a .zarr output",
            a.output.display()
        )));
    }
    let format = if a.show_edges {
        let f = format_for(&a.output, a.format)?;
        if !matches!(f, Format::Png8 | Format::Png16) {
            return Err(CliError(format!("--show-edges writes an RGB PNG; {} is not a .png", a.output.display())));
        }
        f
    } else {
        format_for(&a.output, a.format)?
    };

    let (data, tiling, range, mapping) = match (&a.from, &a.noise) {
        (Some(from), _) => {
            crate::plane::refuse_noise_flags_with_from(a)?;
            let map = read_within_limit(from, tw, th, a.level, format, a.limit.bytes())?;
            refuse_inputs(&[&a.output], &[&map.image_path, &map.sidecar_path])?;
            let s = &map.sidecar;
            if map.image.channels != 1 {
                return Err(CliError(format!(
                    "{}: plane reads single-channel maps; this one has {} channels",
                    from.display(),
                    map.image.channels
                )));
            }
            let tiling = s.tiling();
            check_level(a.level, &tiling)?;
            let (_, mapping) = a.mapping.build(s.colors, s.seed)?;
            let data = if a.level == 0 {
                let (w, h) = (tw as u64 * s.tile_size as u64, th as u64 * s.tile_size as u64);
                let sampler = WangSampler::new(&map.image.data, 1, &tiling, &mapping)?;
                let t = s.tile_size as i64;
                sampler.region(ox as i64 * t, oy as i64 * t, w as usize, h as usize)
            } else {
                let chain = MipChain::new(map.image.data.clone(), 1, &tiling, Some(a.level + 1))?;
                let sampler = ChainSampler::new(&chain, &mapping)?;
                let t = chain.tile(a.level);
                sampler.region(a.level, ox as i64 * t as i64, oy as i64 * t as i64, tw as usize * t, th as usize * t)
            };
            let range = ValueRange::new(s.value.min, s.value.max)?;
            // A sanity check that the sidecar describes a noise we know (for the record).
            let _ = spec_from_sidecar(s, from);
            (data, tiling, range, mapping)
        }
        (None, Some(noise)) => {
            let spec = a.noise_args.spec(noise)?;
            let tiling = a.tiling.spec()?;
            check_level(a.level, &tiling)?;
            let (w, h) = (tw as u64 * tiling.tile_size as u64, th as u64 * tiling.tile_size as u64);
            check_memory("a plane", w, h, 1, format, a.limit.bytes())?;
            let (_, mapping) = a.mapping.build(tiling.colors, spec.seed)?;
            let field = Field::new(&spec, &Addressing::WangPlane(tiling, mapping.clone()))?;
            let t = tiling.tile_size as i64;
            wangnoise::raster::check_region(&field, ox as i64 * t, oy as i64 * t, w as usize, h as usize)
                .map_err(|e| CliError(format!("--origin {} --tiles {}: {e}", a.origin, a.tiles)))?;
            let bar = progress::rows(h, "plane");
            let tick = |n: u64| bar.inc(n);
            let t = tiling.tile_size as i64;
            let data = render_region(
                &field,
                ox as i64 * t,
                oy as i64 * t,
                w as usize,
                h as usize,
                RenderPath::Optimized,
                Some(&tick),
            );
            bar.finish_and_clear();
            check_finite(&data, "the plane")?;
            let range = value_range(&spec, &data, a.range)?;
            // Level L: the region is whole tiles, so its reduction is the chain's (tile by tile).
            let (mut data, mut rw, mut rh) = (data, w as usize, h as usize);
            for _ in 0..a.level {
                data = reduce_box_rect(&data, rw, rh, 1);
                (rw, rh) = (rw / 2, rh / 2);
            }
            (data, tiling, range, mapping)
        }
        (None, None) => {
            return Err(CliError("plane needs a noise to evaluate (e.g. `plane perlin`) or --from MAP.json".into()))
        }
    };

    let tile = tiling.tile_size >> a.level;
    let (w, h) = (tw as usize * tile as usize, th as usize * tile as usize);
    create_parent(&a.output)?;
    if a.show_edges {
        let mut rgb = grey_rgb(&data, &range);
        let t = tile as i64;
        // Corner tiles: an edge's color is the pair of its corner colors (as the sidecar lists).
        let tile_at = |x: i32, y: i32| match tiling.kind {
            TileKind::Edge => mapping.tile(x, y),
            TileKind::Corner => {
                let (k, c) = (tiling.colors, Placement::corner_tile(&mapping, x, y));
                Tile { w: c.nw * k + c.sw, e: c.ne * k + c.se, n: c.nw * k + c.ne, s: c.sw * k + c.se }
            }
        };
        draw_edges(&mut rgb, w, h, ox as i64 * t, oy as i64 * t, tile, &tile_at);
        write_png_rgb8(&a.output, w, h, &rgb)?;
    } else {
        write_image(&a.output, &MapImage::grey(w, h, data)?, format, range)?;
    }
    say!("wrote {} ({w}x{h} pixels, {tw}x{th} tiles)", a.output.display())?;
    Ok(())
}

/// With `--from`, the map's sidecar fixes the noise, its tiling and its value range: refuse the
/// flags that would set them.
pub(crate) fn refuse_noise_flags_with_from(a: &PlaneArgs) -> Result<(), CliError> {
    let given = a.noise_args.given_flags();
    if !given.is_empty() {
        return Err(CliError(format!(
            "{} cannot be used with --from: the map's sidecar fixes the noise and its parameters",
            given.join(", ")
        )));
    }
    refuse_given(
        &[TILING_FLAGS, &["range"]].concat(),
        "with --from: the map's sidecar fixes the noise, its tiling and its value range",
    )
}

/// Refuse a `--level` beyond one texel a tile.
fn check_level(level: u32, tiling: &TilingSpec) -> Result<(), CliError> {
    let most = mip_level_count(tiling.tile_size) - 1;
    if level > most {
        return Err(CliError(format!(
            "--level {level}: accepted 0 to {most} for tile size {} (a level keeps a whole number of pixels a tile)",
            tiling.tile_size
        )));
    }
    Ok(())
}

/// Read the map of `plane --from` if reading it and the `tw x th` tile plane fit `limit`.
fn read_within_limit(
    from: &Path,
    tw: u32,
    th: u32,
    level: u32,
    format: Format,
    limit: u64,
) -> Result<wangnoise_io::LoadedMap, CliError> {
    read_map_plus(from, limit, |s| {
        let tile = (s.tile_size >> level.min(31)) as u64;
        let (w, h) = (tw as u64 * tile, th as u64 * tile);
        // Plus the map's chain (4/3 of it in f32) for --level.
        let chain = if level > 0 { (s.width as u64 * s.height as u64 * 4 / 3 + 1) * 4 } else { 0 };
        (w * h * format.bytes_per_sample() + chain, format!("a plane of {w}x{h} pixels"))
    })
}

/// Read the map of `plane --from` if reading it and what `more` says the work needs besides
/// (bytes, and what for) fit `limit`, checked from the sidecar before the image is read.
pub(crate) fn read_map_plus(
    from: &Path,
    limit: u64,
    more: impl Fn(&wangnoise_io::Sidecar) -> (u64, String),
) -> Result<wangnoise_io::LoadedMap, CliError> {
    let is_json = from.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let json = if is_json { from.to_path_buf() } else { wangnoise_io::sidecar_path_for(from) };
    // A missing or bad sidecar is reported by read_map with the full story.
    if let Ok(s) = wangnoise_io::read_sidecar(&json) {
        let image = match (&s.image, s.value.format()) {
            _ if !is_json => from.to_path_buf(),
            (Some(name), _) => json.with_file_name(name),
            (None, Ok(f)) => json.with_extension(f.extension()),
            (None, Err(_)) => json.clone(),
        };
        let file_len = std::fs::metadata(image).map(|m| m.len()).unwrap_or(0);
        let (extra, what) = more(&s);
        let need = wangnoise_io::map_read_estimate(&s, file_len).saturating_add(extra);
        if need > limit {
            let what = format!("reading the {}x{} map and {what}", s.width, s.height);
            return Err(wangnoise::Error::TooLarge { what, bytes: need, limit }.into());
        }
    }
    Ok(wangnoise_io::read_map_within(from, limit)?)
}
