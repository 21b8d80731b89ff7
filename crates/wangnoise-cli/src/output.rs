//! Turning rendered buffers into files: maps with sidecars, plain images, edge overlays.

use crate::CliError;
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use wangnoise::field::{NoiseSpec, TilingSpec};
use wangnoise::tiling::Tile;
pub use wangnoise_io::noise_json;
use wangnoise_io::{Format, MapImage, Sidecar, ValueRange};

/// How PNG maps values to [0, 1].
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum RangeArg {
    /// The noise's documented range (e.g. [-1, 1] for the Perlin family).
    Nominal,
    /// The measured min and max of the image.
    Measured,
}

pub fn format_for(path: &Path, format: Option<Format>) -> Result<Format, CliError> {
    // Before any work: an output that cannot be written is refused now, not after rendering.
    wangnoise_io::check_output(path)?;
    match format {
        Some(f) => {
            let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
            if ext != f.extension() {
                return Err(CliError(format!(
                    "output {} does not end in .{} as --format {} writes",
                    path.display(),
                    f.extension(),
                    f.name()
                )));
            }
            Ok(f)
        }
        None => Ok(Format::from_path(path)?),
    }
}

pub fn value_range(spec: &NoiseSpec, data: &[f32], arg: RangeArg) -> Result<ValueRange, CliError> {
    Ok(match arg {
        RangeArg::Nominal => {
            let (lo, hi) = spec.noise.nominal_range();
            ValueRange::new(lo as f64, hi as f64)?
        }
        RangeArg::Measured => ValueRange::measure(data)?,
    })
}

/// Refuse every output that is one of the inputs (same device and inode, through symlinks):
/// writing it would destroy what is being read.
pub fn refuse_inputs(outputs: &[&Path], inputs: &[&Path]) -> Result<(), CliError> {
    for o in outputs {
        if let Some(i) = inputs.iter().find(|i| wangnoise_io::same_file(o, i)) {
            return Err(CliError(format!(
                "output {} is the input {}: choose another output name",
                o.display(),
                i.display()
            )));
        }
    }
    Ok(())
}

/// Before a map is written to `image`: its sidecar's place must be free, hold this image's own
/// sidecar, or `force` must be given. Otherwise the write would replace another map's sidecar
/// (orphaning its image) or a JSON file that is not a sidecar at all. Returns a note of what
/// `force` replaces.
pub fn check_sidecar_slot(image: &Path, force: bool) -> Result<Option<String>, CliError> {
    let json = wangnoise_io::sidecar_path_for(image);
    if std::fs::symlink_metadata(&json).is_err() {
        return Ok(None);
    }
    let ours = image.file_name().and_then(|n| n.to_str());
    let problem =
        match std::fs::read_to_string(&json).ok().and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok()) {
            Some(v) if v.get("format").and_then(|f| f.as_str()) == Some(wangnoise_io::SIDECAR_FORMAT) => {
                let named = v.get("image").and_then(|i| i.as_str());
                match named {
                    Some(other) if Some(other) != ours && json.with_file_name(other).exists() => {
                        format!(
                            "{} is the sidecar of {other}; writing {} would replace it and leave {other} without one",
                            json.display(),
                            image.display()
                        )
                    }
                    _ => return Ok(None),
                }
            }
            _ => format!("{} exists and is not a wangnoise sidecar; writing the map would replace it", json.display()),
        };
    if force {
        return Ok(Some(format!("note: --force: {problem}")));
    }
    Err(CliError(format!("{problem}: choose another output name, or pass --force")))
}

/// Refuse rendering and writing a `width x height` image of `channels` in `format` whose
/// estimate exceeds `limit`, before any work starts.
pub fn check_memory(
    what: &str,
    width: u64,
    height: u64,
    channels: u64,
    format: Format,
    limit: u64,
) -> Result<(), CliError> {
    let bytes = width.saturating_mul(height).saturating_mul(channels).saturating_mul(format.bytes_per_sample());
    if bytes > limit {
        let what = format!("{what} of {width}x{height} pixels");
        return Err(wangnoise::Error::TooLarge { what, bytes, limit }.into());
    }
    Ok(())
}

/// Refuse a buffer with a non-finite value: no noise may write one without an error.
pub fn check_finite(data: &[f32], what: &str) -> Result<(), CliError> {
    // A branch-free pass over blocks first (it vectorises; `position` stops per sample).
    let finite = |c: &[f32]| c.iter().fold(true, |ok, v| ok & v.is_finite());
    if data.par_chunks(1 << 16).all(finite) {
        return Ok(());
    }
    match data.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(CliError(format!(
            "{what} has {} non-finite value(s) (the first, {}, at sample {i}); nothing was written",
            data.iter().filter(|v| !v.is_finite()).count(),
            data[i]
        ))),
    }
}

/// The noise spec a sidecar records, with the file named in the error.
pub fn spec_from_sidecar(s: &Sidecar, path: &Path) -> Result<NoiseSpec, CliError> {
    wangnoise_io::spec_from_sidecar(s).map_err(|e| CliError(format!("{}: {e}", path.display())))
}

/// Create the folder an output file goes into (`-o maps/perlin.png` in an empty folder). Called
/// just before writing, so a refused request leaves no empty folder behind.
pub fn create_parent(path: &Path) -> Result<(), CliError> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => std::fs::create_dir_all(dir)
            .map_err(|e| CliError(format!("cannot create folder {} for {}: {e}", dir.display(), path.display()))),
        _ => Ok(()),
    }
}

/// The sidecar of a noise's Wang map.
pub fn map_sidecar(
    spec: &NoiseSpec,
    tiling: &TilingSpec,
    band: u32,
    format: Format,
    range: ValueRange,
) -> Result<Sidecar, CliError> {
    let side = tiling.map_side() as u32;
    let (seed, cell) = (spec.seed, spec.cell_size);
    let sidecar =
        Sidecar::new(noise_json(spec), seed, tiling.colors, tiling.tile_size, cell, band, side, side, format, range)?;
    Ok(sidecar.with_tile_kind(tiling.kind)?.with_variants(tiling.variants)?)
}

#[allow(clippy::too_many_arguments)]
pub fn write_map_files(
    path: &Path,
    data: Vec<f32>,
    spec: &NoiseSpec,
    tiling: &TilingSpec,
    band: u32,
    format: Format,
    range: ValueRange,
) -> Result<PathBuf, CliError> {
    let img = MapImage::grey(tiling.map_width() as usize, tiling.map_side() as usize, data)?;
    let sidecar = map_sidecar(spec, tiling, band, format, range)?;
    create_parent(path)?;
    wangnoise_io::write_map(path, &img, &sidecar, format)?;
    Ok(wangnoise_io::sidecar_path_for(path))
}

/// Palette for edge colors in overlays (up to 16 colors).
pub const EDGE_PALETTE: [[u8; 3]; 16] = [
    [230, 80, 40],
    [40, 170, 230],
    [250, 200, 30],
    [120, 200, 60],
    [190, 80, 220],
    [240, 240, 240],
    [20, 20, 20],
    [255, 130, 170],
    [0, 120, 110],
    [150, 100, 40],
    [90, 90, 200],
    [200, 200, 90],
    [255, 90, 0],
    [0, 200, 200],
    [130, 0, 60],
    [100, 255, 160],
];

/// Grey RGB image of a single-channel buffer over `range`.
pub fn grey_rgb(data: &[f32], range: &ValueRange) -> Vec<u8> {
    data.iter()
        .flat_map(|&v| {
            let g = (range.to_unit(v) * 255.0).round() as u8;
            [g, g, g]
        })
        .collect()
}

/// Draw the edge colors of a region whose top-left pixel is `(x0, y0)` as strips inside each
/// tile along its edges; `tile_at` gives the tile at tile coordinates.
pub fn draw_edges(
    rgb: &mut [u8],
    width: usize,
    height: usize,
    x0: i64,
    y0: i64,
    tile: u32,
    tile_at: &dyn Fn(i32, i32) -> Tile,
) {
    let s = tile as i64;
    let strip = (s / 32).clamp(1, 4);
    for y in 0..height {
        for x in 0..width {
            let (px, py) = (x0 + x as i64, y0 + y as i64);
            let (lx, ly) = (px.rem_euclid(s), py.rem_euclid(s));
            let near = lx < strip || lx >= s - strip || ly < strip || ly >= s - strip;
            if !near {
                continue;
            }
            let t = tile_at(px.div_euclid(s) as i32, py.div_euclid(s) as i32);
            let color = if lx < strip {
                t.w
            } else if lx >= s - strip {
                t.e
            } else if ly < strip {
                t.n
            } else {
                t.s
            };
            let i = (y * width + x) * 3;
            rgb[i..i + 3].copy_from_slice(&EDGE_PALETTE[color as usize % 16]);
        }
    }
}
