//! `wangnoise demo`: the main job on an embedded default. Writes maps and planes for every
//! noise, the paper's Fig. 8 comparison at equal memory, tile patterns of every mapping, and an
//! `index.html` gallery that shows them with their parameters and measured numbers.

mod gallery;

use crate::output::{draw_edges, grey_rgb, noise_json, write_map_files, EDGE_PALETTE};
use crate::CliError;
use clap::Args;
use gallery::{Gallery, Section};
use std::path::PathBuf;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::{render_map, render_region, WangSampler};
use wangnoise::tiling::pattern::{chi_square_uniform, measure_period, tile_counts};
use wangnoise::tiling::{MappingSpec, TileMapping, WeiLayout};
use wangnoise_io::{write_png_rgb8, Format, ValueRange};

#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Output folder (created if missing).
    #[arg(short, long, default_value = "demo-out")]
    pub output: PathBuf,
}

/// The demo's tile set: the paper's 16 tiles of 128 pixels (a 512^2 map).
const TILING: TilingSpec = TilingSpec { colours: 2, tile_size: 128, band: None };

struct Ctx {
    dir: PathBuf,
    gallery: Gallery,
}

impl Ctx {
    fn path(&self, rel: &str) -> PathBuf {
        self.dir.join(rel)
    }
    fn png_rgb(&self, rel: &str, w: usize, h: usize, rgb: &[u8]) -> Result<String, CliError> {
        write_png_rgb8(self.path(rel), w, h, rgb)?;
        Ok(rel.to_string())
    }
}

pub fn run(a: &DemoArgs) -> Result<(), CliError> {
    for sub in ["", "maps", "planes", "fig8", "patterns"] {
        let d = a.output.join(sub);
        std::fs::create_dir_all(&d).map_err(|e| CliError(format!("cannot create {}: {e}", d.display())))?;
    }
    let mut ctx = Ctx { dir: a.output.clone(), gallery: Gallery::new("wangnoise demo") };
    let steps: [(&str, fn(&mut Ctx) -> Result<(), CliError>); 4] =
        [("noises", noises), ("fBm and turbulence", fractals), ("Fig. 8", fig8), ("tile patterns", patterns)];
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
    println!("wrote {}", index.display());
    Ok(())
}

fn nominal(spec: &NoiseSpec) -> Result<ValueRange, CliError> {
    let (lo, hi) = spec.noise.nominal_range();
    Ok(ValueRange::new(lo as f64, hi as f64)?)
}

/// A map of `spec`, written as PNG + sidecar, a copy with its tiles' edge colours drawn, and a
/// plane laid from it. Returns the figure entries.
fn map_and_plane(ctx: &mut Ctx, name: &str, spec: &NoiseSpec, section: &mut Section) -> Result<(), CliError> {
    let t = TILING;
    let field = Field::new(spec, &Addressing::WangMap(t))?;
    let map = render_map(&field, &t, RenderPath::Optimized, None);
    let side = t.map_side() as usize;
    let range = nominal(spec)?;
    // Pictures use the map's measured range (full contrast); the map file keeps the nominal one.
    let shown = ValueRange::measure(&map)?;
    let band = t.band.unwrap_or(spec.noise.reach().min_band());
    let map_rel = format!("maps/{name}.png");
    write_map_files(&ctx.path(&map_rel), map.clone(), spec, &t, band, Format::Png16, range)?;

    let layout = WeiLayout::new(t.colours)?;
    let mut rgb = grey_rgb(&map, &shown);
    draw_edges(&mut rgb, side, side, 0, 0, t.tile_size, &|x, y| {
        layout.tile_at(x as u32 % layout.side(), y as u32 % layout.side())
    });
    let tiles_rel = ctx.png_rgb(&format!("maps/{name}-tiles.png"), side, side, &rgb)?;

    // The same noise without tiling (the paper's Fig. 3 beside Fig. 5).
    let plain = Field::new(spec, &Addressing::Unbounded)?;
    let unb = render_region(&plain, 0, 0, side, side, RenderPath::Optimized, None);
    let unb_rel = ctx.png_rgb(&format!("maps/{name}-unbounded.png"), side, side, &grey_rgb(&unb, &shown))?;

    // A plane of 12 x 6 tiles laid by the default mapping, and its edge colours.
    let mapping = TileMapping::new(&MappingSpec::Pcg, t.colours, spec.seed)?;
    let sampler = WangSampler::new(&map, 1, &t, &mapping)?;
    let (pw, ph) = (12 * t.tile_size as usize, 6 * t.tile_size as usize);
    let plane = sampler.region(0, 0, pw, ph);
    let seams = seam_ratio(&plane, pw, ph, t.tile_size as usize);
    let mut prgb = grey_rgb(&plane, &shown);
    let plane_rel = ctx.png_rgb(&format!("planes/{name}.png"), pw, ph, &prgb)?;
    draw_edges(&mut prgb, pw, ph, 0, 0, t.tile_size, &|x, y| mapping.tile(x, y));
    let edges_rel = ctx.png_rgb(&format!("planes/{name}-edges.png"), pw, ph, &prgb)?;

    let params = serde_json::to_string_pretty(&serde_json::json!({
        "noise": noise_json(spec), "seed": spec.seed, "cell_size": spec.cell_size,
        "colors": t.colours, "tile_size": t.tile_size, "band": band, "mapping": "pcg",
    }))
    .expect("json");
    section.figure(&unb_rel, &format!("{name}: unbounded, {side}x{side}"));
    section.figure(&map_rel, &format!("{name}: Wang map, 16 tiles of {} px (sidecar: maps/{name}.json)", t.tile_size));
    section.figure(&tiles_rel, &format!("{name}: the map's tiles with their edge colours"));
    section.wide_figure(&plane_rel, &format!("{name}: 12x6 tiles of the plane laid from the map by pcg"));
    section.wide_figure(&edges_rel, &format!("{name}: the same plane with each tile's edge colours"));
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
         edge colours: orange = 0, blue = 1), and as a plane laid from the map. The table gives the mean jump \
         between neighbouring pixels across tile seams and inside tiles: equal means seamless.",
    );
    sec.table_header(&["noise", "mean jump across seams", "mean jump inside tiles", "ratio"]);
    for name in NoiseKind::NAMES {
        let kind = NoiseKind::by_name(name)?;
        let cell = default_cell(&kind);
        let spec = NoiseSpec::new(kind, cell, 7);
        map_and_plane(ctx, name, &spec, &mut sec)?;
    }
    ctx.gallery.push(sec);
    Ok(())
}

/// Cell size the demo uses for a noise (its grid must divide the 128-pixel tile).
fn default_cell(_kind: &NoiseKind) -> u32 {
    16
}

fn fractals(ctx: &mut Ctx) -> Result<(), CliError> {
    let mut sec = Section::new(
        "fBm and turbulence",
        "Five octaves, each obeying the Wang rule at its own cell size (32, 16, 8, 4, 2 pixels), so the sum is itself a Wang map.",
    );
    sec.table_header(&["texture", "mean jump across seams", "mean jump inside tiles", "ratio"]);
    for (name, mode) in [("perlin-fbm", FractalMode::Fbm), ("perlin-turbulence", FractalMode::Turbulence)] {
        let mut spec = NoiseSpec::new(NoiseKind::by_name("perlin")?, 32, 3);
        spec.fractal = Fractal { mode, octaves: 5, lacunarity: 2, gain: 0.5 };
        map_and_plane(ctx, name, &spec, &mut sec)?;
    }
    ctx.gallery.push(sec);
    Ok(())
}

/// The paper's Fig. 8: a 1024^2 periodic texture tiled plainly beside a 512^2 map of 16 tiles
/// laid by the hash, over the same 2048 x 1024 area; the map needs a quarter of the memory.
fn fig8(ctx: &mut Ctx) -> Result<(), CliError> {
    let mut spec = NoiseSpec::new(NoiseKind::by_name("perlin")?, 16, 11);
    spec.fractal = Fractal { mode: FractalMode::Fbm, octaves: 4, lacunarity: 2, gain: 0.5 };
    let range = nominal(&spec)?;
    let (w, h) = (2048usize, 1024usize);

    let periodic = Field::new(&spec, &Addressing::Periodic { period: 1024 })?;
    let texture = render_region(&periodic, 0, 0, 1024, 1024, RenderPath::Optimized, None);
    let tiled: Vec<f32> =
        (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| texture[(y % 1024) * 1024 + x % 1024]).collect();
    let shown = ValueRange::measure(&texture)?;
    let periodic_rel = ctx.png_rgb("fig8/periodic-tiled.png", w, h, &grey_rgb(&tiled, &shown))?;

    let t = TILING;
    let field = Field::new(&spec, &Addressing::WangMap(t))?;
    let map = render_map(&field, &t, RenderPath::Optimized, None);
    write_map_files(&ctx.path("fig8/wang-map.png"), map.clone(), &spec, &t, 0, Format::Png16, range)?;
    let mapping = TileMapping::new(&MappingSpec::Pcg, t.colours, 1)?;
    let plane = WangSampler::new(&map, 1, &t, &mapping)?.region(0, 0, w, h);
    let wang_rel = ctx.png_rgb("fig8/wang-plane.png", w, h, &grey_rgb(&plane, &shown))?;

    let mut sec = Section::new(
        "Fig. 8: equal area, a quarter of the memory",
        "Top: a 1024x1024 periodic fBm texture (4 MiB as float32) repeated plainly; the repetition every 1024 pixels \
         is visible. Bottom: a 512x512 Wang map (1 MiB) of 16 tiles of 128x128 laid by the pcg hash: no period.",
    );
    sec.wide_figure(&periodic_rel, "plain tiling of a 1024x1024 periodic texture (period 1024 px)");
    sec.wide_figure(&wang_rel, "Wang tiling of a 512x512 map (fig8/wang-map.png, 16 tiles, pcg mapping)");
    sec.table_header(&["surface", "texture memory (float32)", "period"]);
    sec.row(&["plain tiling".into(), "4 MiB (1024x1024)".into(), "1024 px".into()]);
    sec.row(&["Wang tiling".into(), "1 MiB (512x512)".into(), "none measured within 300 tiles".into()]);
    ctx.gallery.push(sec);
    Ok(())
}

/// Tile patterns of every mapping (the paper's Fig. 6): 128 x 64 tiles, each tile coloured by
/// its place in the map; with each mapping's tile-frequency chi-square and measured period.
fn patterns(ctx: &mut Ctx) -> Result<(), CliError> {
    let mut sec = Section::new(
        "Tile patterns (Fig. 6)",
        "128 x 64 tiles per mapping, each drawn as 4x4 pixels coloured by its map position (16 tiles, 16 colours). \
         Chi-square of tile frequencies over the window (15 degrees of freedom; p = 0.001 at 37.7) and the period \
         measured by searching for the smallest shift that maps the pattern onto itself.",
    );
    sec.table_header(&["mapping", "chi-square (128x64 tiles)", "measured period (x, y)"]);
    let layout = WeiLayout::new(2)?;
    let (tw, th, px) = (128usize, 64usize, 4usize);
    for spec in ["stochastic", "perm:32", "perm:64", "bbs", "md5", "pcg"] {
        let mspec: MappingSpec = spec.parse()?;
        let m = TileMapping::new(&mspec, 2, 1)?;
        let mut rgb = vec![0u8; tw * px * th * px * 3];
        for ty in 0..th {
            for tx in 0..tw {
                let (col, row) = layout.position(m.tile(tx as i32, ty as i32));
                let c = EDGE_PALETTE[(row * 4 + col) as usize];
                for dy in 0..px {
                    for dx in 0..px {
                        let i = ((ty * px + dy) * tw * px + tx * px + dx) * 3;
                        rgb[i..i + 3].copy_from_slice(&c);
                    }
                }
            }
        }
        let file = format!("patterns/{}.png", spec.replace(':', "-"));
        let rel = ctx.png_rgb(&file, tw * px, th * px, &rgb)?;
        let chi = chi_square_uniform(&tile_counts(&m, 0, 0, tw as u32, th as u32));
        let (pxm, pym) = measure_period(&m, 300, 16);
        let show = |p: Option<u32>| p.map_or("none up to 300".to_string(), |v| v.to_string());
        sec.figure(&rel, &format!("{} ({})", spec, mspec));
        sec.row(&[mspec.to_string(), format!("{chi:.1}"), format!("{}, {}", show(pxm), show(pym))]);
    }
    ctx.gallery.push(sec);
    Ok(())
}
