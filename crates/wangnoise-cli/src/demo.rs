//! `wangnoise demo`: the main job on an embedded default. Writes fBm on the Wang plane beside a
//! periodic texture of equal memory (`demo/showcase.rs`), maps and planes for every noise, the
//! paper's Tables 1-2 and Figs. 6-8 (`demo/paper.rs`), solid noise on Wang cubes (`demo/solid.rs`), the README's pictures (`readme/`), and an
//! `index.html` gallery that shows them with their parameters and measured numbers.

mod cells;
mod gallery;
mod horizon;
mod paper;
mod picture;
mod showcase;
mod solid;

use crate::output::{draw_edges, grey_rgb, noise_json, write_map_files};
use crate::CliError;
use clap::Args;
use gallery::{Gallery, Section};
use picture::Shown;
use std::path::PathBuf;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::{render_map, render_region, WangSampler};
use wangnoise::tiling::{MappingSpec, TileMapping, WeiLayout};
use wangnoise_io::{write_png_grey8, write_png_rgb8, Format, ValueRange};

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Output folder (created if missing).
    #[arg(short, long, default_value = "demo-out")]
    pub output: PathBuf,
}

/// The demo's tile set: the paper's 16 tiles of 128 pixels (a 512^2 map).
const TILING: TilingSpec = TilingSpec::edge(2, 128);

struct Ctx {
    dir: PathBuf,
    gallery: Gallery,
    /// Every number the paper steps measure: figure, quantity, value, note.
    numbers: Vec<[String; 4]>,
}

impl Ctx {
    fn path(&self, rel: &str) -> PathBuf {
        self.dir.join(rel)
    }
    fn png_grey(&self, rel: &str, w: usize, h: usize, grey: &[u8]) -> Result<String, CliError> {
        write_png_grey8(self.path(rel), w, h, grey)?;
        Ok(rel.to_string())
    }
    fn png_rgb(&self, rel: &str, w: usize, h: usize, rgb: &[u8]) -> Result<String, CliError> {
        write_png_rgb8(self.path(rel), w, h, rgb)?;
        Ok(rel.to_string())
    }
}

pub fn run(a: &DemoArgs) -> Result<(), CliError> {
    for sub in ["", "maps", "planes", "fig8", "patterns", "tables", "textures", "showcase", "readme", "mips", "solid"] {
        let d = a.output.join(sub);
        std::fs::create_dir_all(&d).map_err(|e| CliError(format!("cannot create {}: {e}", d.display())))?;
    }
    let mut ctx = Ctx { dir: a.output.clone(), gallery: Gallery::new("wangnoise demo"), numbers: Vec::new() };
    let steps: [(&str, fn(&mut Ctx) -> Result<(), CliError>); 11] = [
        ("plane at a glance", showcase::showcase),
        ("mip chains", horizon::horizon),
        ("Fig. 7", paper::fig7),
        ("noises", noises),
        ("Fig. 5e", cells::worley_separated),
        ("fBm and turbulence", fractals),
        ("Tables 1-2", paper::tables),
        ("Fig. 6", paper::fig6),
        ("Fig. 8", paper::fig8),
        ("solid noise", solid::solid),
        ("every number", paper::numbers),
    ];
    let bar = indicatif::ProgressBar::new(steps.len() as u64);
    bar.set_style(indicatif::ProgressStyle::with_template("{msg:>20} [{bar:30}] {pos}/{len}").expect("template"));
    for (name, step) in steps {
        bar.set_message(name);
        step(&mut ctx)?;
        bar.inc(1);
    }
    bar.finish_and_clear();
    let index = a.output.join("index.html");
    wangnoise_io::write_text_atomic(&index, &ctx.gallery.html())?;
    say!("wrote {}", index.display())?;
    Ok(())
}

/// Record one number for the closing table of every number.
fn note(ctx: &mut Ctx, figure: &str, quantity: &str, value: String, remark: &str) {
    ctx.numbers.push([figure.to_string(), quantity.to_string(), value, remark.to_string()]);
}

fn nominal(spec: &NoiseSpec) -> Result<ValueRange, CliError> {
    let (lo, hi) = spec.noise.nominal_range();
    Ok(ValueRange::new(lo as f64, hi as f64)?)
}

/// A map of `spec`, written as PNG + sidecar, a copy with its tiles' edge colors drawn, and a
/// plane laid from it. Returns the figure entries.
fn map_and_plane(ctx: &mut Ctx, name: &str, spec: &NoiseSpec, section: &mut Section) -> Result<(), CliError> {
    let t = TILING;
    let field = Field::new(spec, &Addressing::WangMap(t))?;
    let map = render_map(&field, &t, RenderPath::Optimized, None);
    let side = t.map_side() as usize;
    let range = nominal(spec)?;
    let band = t.band.unwrap_or(spec.noise.reach().min_band());
    let map_rel = format!("maps/{name}.png");
    write_map_files(&ctx.path(&map_rel), map.clone(), spec, &t, band, Format::Png16, range)?;

    // Every picture is drawn over its own range (the map file keeps the nominal one).
    let shown = Shown::of(spec, &map)?;
    let preview_rel = ctx.png_grey(&format!("maps/{name}-preview.png"), side, side, &shown.grey8(&map))?;
    let layout = WeiLayout::new(t.colors)?;
    let mut rgb = grey_rgb(&map, &shown.range);
    draw_edges(&mut rgb, side, side, 0, 0, t.tile_size, &|x, y| {
        layout.tile_at(x as u32 % layout.side(), y as u32 % layout.side())
    });
    let tiles_rel = ctx.png_rgb(&format!("maps/{name}-tiles.png"), side, side, &rgb)?;

    // The same noise without tiling (the paper's Fig. 3 beside Fig. 5).
    let plain = Field::new(spec, &Addressing::Unbounded)?;
    let unb = render_region(&plain, 0, 0, side, side, RenderPath::Optimized, None);
    let unb_shown = Shown::of(spec, &unb)?;
    let unb_rel = ctx.png_grey(&format!("maps/{name}-unbounded.png"), side, side, &unb_shown.grey8(&unb))?;

    // A plane of 12 x 6 tiles laid by the default mapping, and its edge colors.
    let mapping = TileMapping::new(&MappingSpec::Pcg, t.colors, spec.seed)?;
    let sampler = WangSampler::new(&map, 1, &t, &mapping)?;
    let (pw, ph) = (12 * t.tile_size as usize, 6 * t.tile_size as usize);
    let plane = sampler.region(0, 0, pw, ph);
    let seams = seam_ratio(&plane, pw, ph, t.tile_size as usize);
    let plane_shown = Shown::of(spec, &plane)?;
    let plane_rel = ctx.png_grey(&format!("planes/{name}.png"), pw, ph, &plane_shown.grey8(&plane))?;
    let mut prgb = grey_rgb(&plane, &plane_shown.range);
    draw_edges(&mut prgb, pw, ph, 0, 0, t.tile_size, &|x, y| mapping.tile(x, y));
    let edges_rel = ctx.png_rgb(&format!("planes/{name}-edges.png"), pw, ph, &prgb)?;

    let params = serde_json::to_string_pretty(&serde_json::json!({
        "noise": noise_json(spec), "seed": spec.seed, "cell_size": spec.cell_size,
        "colors": t.colors, "tile_size": t.tile_size, "band": band, "mapping": "pcg",
    }))
    .expect("json");
    let (lo, hi) = (range.min(), range.max());
    section.figure(&unb_rel, &format!("{name}: unbounded, {side}x{side}; {}", unb_shown.note()));
    section.figure_link(
        &preview_rel,
        &map_rel,
        &format!(
            "{name}: Wang map, 16 tiles of {} px; {} (the linked map file, 16-bit with sidecar maps/{name}.json, \
             stores {lo}..{hi})",
            t.tile_size,
            shown.note()
        ),
    );
    section.figure(&tiles_rel, &format!("{name}: the map's tiles with their edge colors"));
    section.wide_figure(
        &plane_rel,
        &format!("{name}: 12x6 tiles of the plane laid from the map by pcg; {}", plane_shown.note()),
    );
    section.wide_figure(&edges_rel, &format!("{name}: the same plane with each tile's edge colors"));
    section.params(&params);
    section.row(&[
        name.to_string(),
        format!("{:.4}", seams.0),
        format!("{:.4}", seams.1),
        format!("{:.3}", seams.0 / seams.1),
    ]);
    Ok(())
}

/// Mean |neighbour jump| across tile seams and inside tiles.
fn seam_ratio(img: &[f32], w: usize, h: usize, tile: usize) -> (f64, f64) {
    let (mut s, mut sn, mut i, mut inn) = (0.0f64, 0u64, 0.0f64, 0u64);
    for y in 0..h {
        for x in 0..w {
            let v = img[y * w + x] as f64;
            for (nx, ny) in [(x + 1, y), (x, y + 1)] {
                if nx < w && ny < h {
                    let d = (img[ny * w + nx] as f64 - v).abs();
                    let seam = (nx != x && nx % tile == 0) || (ny != y && ny % tile == 0);
                    if seam {
                        s += d;
                        sn += 1;
                    } else {
                        i += d;
                        inn += 1;
                    }
                }
            }
        }
    }
    (s / sn as f64, i / inn as f64)
}

fn noises(ctx: &mut Ctx) -> Result<(), CliError> {
    let mut sec = Section::new(
        "Noises as Wang maps",
        "Each noise unbounded, as a Wang map of the complete 16-tile set in Wei's layout (tile edges drawn in their \
         edge colors: orange = 0, blue = 1), and as a plane laid from the map. The table gives the mean jump \
         between neighbouring pixels across tile seams and inside tiles: equal means seamless.",
    );
    sec.table_header(&["noise", "mean jump across seams", "mean jump inside tiles", "ratio"]);
    for name in NoiseKind::NAMES {
        let (kind, cell) = demo_kind(name)?;
        let spec = NoiseSpec::new(kind, cell, 7);
        map_and_plane(ctx, name, &spec, &mut sec)?;
    }
    ctx.gallery.push(sec);
    Ok(())
}

/// Worley's points per cell in the demo ([`demo_kind`]).
pub(super) const DEMO_WORLEY_POINTS: f64 = 0.8;

/// The noise the demo shows by this name, and its cell size (its grid must divide the 128-pixel
/// tile). Gabor's cell is its kernel radius: 16 px (a = 0.061) is the nearest divisor of the
/// tile to the reference's a = 0.05 (radius 19.5 px). Worley: the paper's figures space the
/// features about 23 px apart (at the default 2 points per 16 px cell they crowd into dots);
/// 0.8 points per 16 px cell space them 18 px apart, the most a 128 px tile holds: the exact
/// search reaches 3 cells there, and a tile must hold 2 x 3 + 1 (docs/noises.md).
pub(super) fn demo_kind(name: &str) -> Result<(NoiseKind, u32), CliError> {
    Ok(match NoiseKind::by_name(name)? {
        NoiseKind::Worley { poisson, metric, output, .. } => {
            (NoiseKind::Worley { points: DEMO_WORLEY_POINTS, poisson, metric, output }, 16)
        }
        kind => (kind, 16),
    })
}

fn fractals(ctx: &mut Ctx) -> Result<(), CliError> {
    let mut sec = Section::new(
        "fBm and turbulence",
        "Five octaves, each obeying the Wang rule at its own cell size (32, 16, 8, 4, 2 pixels), so the sum is itself a Wang map.",
    );
    sec.table_header(&["texture", "mean jump across seams", "mean jump inside tiles", "ratio"]);
    for (name, mode) in [("perlin-fbm", FractalMode::Fbm), ("perlin-turbulence", FractalMode::Turbulence)] {
        let spec = perlin_fractal(mode)?;
        map_and_plane(ctx, name, &spec, &mut sec)?;
    }
    ctx.gallery.push(sec);
    Ok(())
}

/// The demo's Perlin fBm and turbulence: five octaves from 32 px, so that each 128 px tile holds
/// 4 x 4 cells of the first octave.
fn perlin_fractal(mode: FractalMode) -> Result<NoiseSpec, CliError> {
    let mut spec = NoiseSpec::new(NoiseKind::by_name("perlin")?, 32, 3);
    spec.fractal = Fractal { mode, octaves: 5, lacunarity: 2, gain: 0.5 };
    Ok(spec)
}
