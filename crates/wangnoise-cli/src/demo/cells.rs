//! The paper's Fig. 5e: the Worley map broken into its 16 tiles, drawn apart with their edge
//! colors beside each edge, so that equal borders of equal colors can be compared by eye.

use super::picture::Shown;
use super::{demo_kind, Ctx, DEMO_WORLEY_POINTS, TILING};
use crate::output::{grey_rgb, EDGE_PALETTE};
use crate::CliError;
use wangnoise::field::{Addressing, Field, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::render_map;
use wangnoise::tiling::WeiLayout;
use wangnoise_io::ValueRange;

/// Pixels between neighbouring tiles, and the width of the edge-color strips in the gap.
const GAP: usize = 24;
const STRIP: usize = 5;
const BACKGROUND: [u8; 3] = [255, 255, 255];

/// The map's tiles laid out in the map's own order, `GAP` pixels apart, each edge's color
/// drawn as a strip just outside it (one pixel away). Returns the image and its size.
pub(super) fn separated_rgb(
    map: &[f32],
    t: &TilingSpec,
    shown: &ValueRange,
) -> Result<(Vec<u8>, usize, usize), CliError> {
    let layout = WeiLayout::new(t.colors)?;
    let n = layout.side() as usize;
    let s = t.tile_size as usize;
    let side = n * s;
    let grey = grey_rgb(map, shown);
    let w = n * s + (n + 1) * GAP;
    let mut rgb: Vec<u8> = std::iter::repeat(BACKGROUND).take(w * w).flatten().collect();
    let mut put = |x: usize, y: usize, c: &[u8]| rgb[(y * w + x) * 3..(y * w + x) * 3 + 3].copy_from_slice(c);
    for row in 0..n {
        for col in 0..n {
            let tile = layout.tile_at(col as u32, row as u32);
            let (x0, y0) = (GAP + col * (s + GAP), GAP + row * (s + GAP));
            for ly in 0..s {
                for lx in 0..s {
                    let src = ((row * s + ly) * side + col * s + lx) * 3;
                    put(x0 + lx, y0 + ly, &grey[src..src + 3]);
                }
            }
            let color = |k: u32| EDGE_PALETTE[k as usize % EDGE_PALETTE.len()];
            for d in 1..=STRIP {
                for l in 0..s {
                    put(x0 - d - 1, y0 + l, &color(tile.w));
                    put(x0 + s + d, y0 + l, &color(tile.e));
                    put(x0 + l, y0 - d - 1, &color(tile.n));
                    put(x0 + l, y0 + s + d, &color(tile.s));
                }
            }
        }
    }
    Ok((rgb, w, w))
}

/// Fig. 5e for Worley noise, with the demo's Worley parameters (the map of `maps/worley.png`).
pub(super) fn worley_separated(ctx: &mut Ctx) -> Result<(), CliError> {
    let (kind, cell) = demo_kind("worley")?;
    let spec = NoiseSpec::new(kind.clone(), cell, 7);
    let t = TILING;
    let field = Field::new(&spec, &Addressing::WangMap(t))?;
    let map = render_map(&field, &t, RenderPath::Optimized, None);
    let shown = Shown::measured(&map)?;
    let (rgb, w, h) = separated_rgb(&map, &t, &shown.range)?;
    let rel = ctx.png_rgb("maps/worley-separated.png", w, h, &rgb)?;
    let band = kind.reach().min_band();
    let intro = format!(
        "The Worley map of the section above (cell size {} pixels, on average {} feature points per cell) broken \
         into its 16 tiles, drawn apart in the map's order with each edge's color beside it (orange = 0, blue = 1). \
         The cells along an edge (a band {band} cells wide: the search's reach at this density) hold the same \
         feature points in every tile with that edge color, so edges of the same color show alike borders: a \
         pixel whose nearest feature points lie in the band is identical in all of them, and on the plane the \
         cells on both sides of an edge join up.",
        spec.cell_size, DEMO_WORLEY_POINTS
    );
    let mut sec = super::gallery::Section::new("Fig. 5e: Worley tiles separated", &intro);
    sec.figure(
        &rel,
        &format!("worley: the 16 tiles of the Wang map, separated, with their edge colors; {}", shown.note()),
    );
    ctx.gallery.push(sec);
    Ok(())
}
