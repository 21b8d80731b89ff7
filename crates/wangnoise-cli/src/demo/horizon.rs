//! The gallery's mip section: the Wang plane seen fading to the horizon through its mip chain
//! and the tile-aware sampler (docs/design.md, "Mip chains"), beside the same plane read at
//! level 0 only (aliasing) and a plain periodic texture of the same memory with its own mips.

use super::gallery::Section;
use super::picture::Shown;
use super::{note, perlin_fractal, Ctx, TILING};
use crate::CliError;
use rayon::prelude::*;
use wangnoise::field::{Addressing, Field, FractalMode, RenderPath};
use wangnoise::raster::mips::{footprint, reduce_box};
use wangnoise::raster::{render_map, render_region, ChainSampler, MipChain};
use wangnoise::tiling::{MappingSpec, TileMapping};

const W: usize = 768;
const H: usize = 320;
/// Camera: `A = height * focal` in plane pixels, focal length in screen pixels.
const FOCAL: f32 = 400.0;
const A: f32 = 40.0 * FOCAL;

/// The ground point under screen pixel `(i, j)` and its screen derivatives (plane pixels a
/// screen pixel); row 0 lies just below the horizon.
fn ground(i: usize, j: usize) -> ((f32, f32), (f32, f32), (f32, f32)) {
    let d = j as f32 + 0.5; // rows below the horizon
    let z = A / d;
    let x = (i as f32 + 0.5 - W as f32 / 2.0) * z / FOCAL;
    ((x, z), (z / FOCAL, 0.0), (-x / d, -z / d))
}

/// Trilinear/anisotropic filtering of a periodic texture's own chain, the same footprint rule
/// as the Wang sampler (wrap-around addressing instead of the tile mapping).
fn periodic_sample(levels: &[Vec<f32>], side: usize, p: (f32, f32), dx: (f32, f32), dy: (f32, f32)) -> f32 {
    let (n, lod, axis) = footprint(dx, dy);
    let last = (levels.len() - 1) as f32;
    let bil = |l: usize, x: f32, y: f32| {
        let s = (side >> l) as i64;
        let sc = (1u32 << l) as f32;
        let (qx, qy) = (x / sc - 0.5, y / sc - 0.5);
        let (x0, y0) = (qx.floor(), qy.floor());
        let (fx, fy) = (qx - x0, qy - y0);
        let at = |i: i64, j: i64| levels[l][(j.rem_euclid(s) * s + i.rem_euclid(s)) as usize];
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = at(x0, y0) + fx * (at(x0 + 1, y0) - at(x0, y0));
        let bottom = at(x0, y0 + 1) + fx * (at(x0 + 1, y0 + 1) - at(x0, y0 + 1));
        top + fy * (bottom - top)
    };
    let mut sum = 0.0;
    for k in 0..n {
        let s = (k as f32 + 0.5) / n as f32 - 0.5;
        let (x, y) = (p.0 + axis.0 * s, p.1 + axis.1 * s);
        let lc = lod.clamp(0.0, last);
        let l0 = lc.floor();
        let t = lc - l0;
        let a = bil(l0 as usize, x, y);
        sum += if t == 0.0 || l0 + 1.0 > last { a } else { a + t * (bil(l0 as usize + 1, x, y) - a) };
    }
    sum / n as f32
}

fn render(f: impl Fn((f32, f32), (f32, f32), (f32, f32)) -> f32 + Sync) -> Vec<f32> {
    let mut out = vec![0.0f32; W * H];
    out.par_chunks_mut(W).enumerate().for_each(|(j, row)| {
        for (i, v) in row.iter_mut().enumerate() {
            let (p, dx, dy) = ground(i, j);
            *v = f(p, dx, dy);
        }
    });
    out
}

pub(super) fn horizon(ctx: &mut Ctx) -> Result<(), CliError> {
    let spec = perlin_fractal(FractalMode::Fbm)?;
    let t = TILING;
    let side = t.map_side() as usize;
    let map = render_map(&Field::new(&spec, &Addressing::WangMap(t))?, &t, RenderPath::Optimized, None);
    let chain = MipChain::new(map, 1, &t, None)?;
    let mapping = TileMapping::new(&MappingSpec::Pcg, t.colors, spec.seed)?;
    let sampler = ChainSampler::new(&chain, &mapping)?;
    let periodic = Field::new(&spec, &Addressing::Periodic { period: side as u32 })?;
    let mut plain = vec![render_region(&periodic, 0, 0, side, side, RenderPath::Optimized, None)];
    while plain.len() < chain.level_count() as usize + 2 {
        let s = side >> (plain.len() - 1);
        plain.push(reduce_box(plain.last().expect("a level"), s, 1));
    }

    let with_mips = render(|p, dx, dy| sampler.sample_grad(p.0, p.1, dx, dy, 0));
    let without = render(|p, _, _| sampler.texel(0, p.0.floor() as i64, p.1.floor() as i64, 0));
    let tiled = render(|p, dx, dy| periodic_sample(&plain, side, p, dx, dy));

    let files = [
        ("mips/horizon-wang-mips.png", &with_mips),
        ("mips/horizon-wang-level0.png", &without),
        ("mips/horizon-periodic-mips.png", &tiled),
    ];
    let (mut rels, mut notes) = (Vec::new(), Vec::new());
    for (rel, data) in files {
        let shown = Shown::measured(data)?;
        rels.push(ctx.png_grey(rel, W, H, &shown.grey8(data))?);
        notes.push(shown.note());
    }
    // How much each view flickers where it is far: the mean jump between neighbouring pixels
    // in the upper quarter (the distance), relative to the lower quarter (near).
    let jitter = |d: &[f32]| {
        let mean = |r0: usize, r1: usize| {
            let mut s = 0.0f64;
            for j in r0..r1 {
                for i in 0..W - 1 {
                    s += (d[j * W + i + 1] - d[j * W + i]).abs() as f64;
                }
            }
            s / ((r1 - r0) * (W - 1)) as f64
        };
        mean(0, H / 4) / mean(3 * H / 4, H)
    };
    let (jm, j0, jp) = (jitter(&with_mips), jitter(&without), jitter(&tiled));
    let mut sec = Section::new(
        "Mip chains: the plane to the horizon",
        &format!(
            "The Perlin fBm Wang map of the first section ({side}x{side}, 16 tiles of {} px) on a ground plane seen \
             in perspective, {W}x{H} pixels: a screen pixel spans {:.2} plane pixels down the view at the bottom \
             row and {:.0} at the top row. Left: through its mip chain ({} levels, box filter, each level a Wang map of its own) and the \
             tile-aware sampler (trilinear, up to {} anisotropic taps, every texel read through the mapping: \
             seamless at every level). Middle: the same plane read at level 0 only, one texel a pixel: far away it \
             aliases into noise. Right: a periodic texture of the same fBm and memory with its own chain and the \
             same filter: no aliasing, but its repeats line up towards the horizon. Distance flicker (mean \
             neighbour jump in the top quarter over the bottom quarter): {jm:.2}, {j0:.2}, {jp:.2}.",
            t.tile_size,
            A / ((H as f32 - 0.5) * (H as f32 - 0.5)),
            A / 0.25,
            chain.level_count(),
            wangnoise::raster::mips::MAX_ANISOTROPY
        ),
    );
    sec.side_by_side(&[
        (&rels[0], &format!("Wang plane with mips and the tile-aware sampler; {}", notes[0])),
        (&rels[1], &format!("the same plane at level 0 only (nearest): aliasing; {}", notes[1])),
        (&rels[2], &format!("a periodic texture of the same fBm with mips: repeats; {}", notes[2])),
    ]);
    ctx.gallery.push(sec);
    note(ctx, "mip chains", "distance flicker, Wang plane with mips", format!("{jm:.3}"), "top / bottom quarter");
    note(ctx, "mip chains", "distance flicker, level 0 only", format!("{j0:.3}"), "top / bottom quarter");
    note(ctx, "mip chains", "distance flicker, periodic texture with mips", format!("{jp:.3}"), "top / bottom quarter");
    Ok(())
}
