//! The gallery's first section: fBm on the Wang plane over a large area, beside the same fBm
//! stored as a periodic texture of equal memory and repeated over the same area. Also writes
//! the README's pictures of both (`readme/`, copied to `docs/images/`).

use super::gallery::Section;
use super::picture::{crop, side_by_side, Shown};
use super::{note, perlin_fractal, Ctx, TILING};
use crate::CliError;
use wangnoise::analysis::{repetition_indices, ImageRef, RepetitionParams};
use wangnoise::field::{Addressing, Field, FractalMode, RenderPath};
use wangnoise::raster::{render_map, render_region, WangSampler};
use wangnoise::tiling::{MappingSpec, TileMapping};

/// The surface both are laid over: 16 x 8 tiles of 128 px.
const W: usize = 2048;
const H: usize = 1024;
/// The README's side-by-side crops: 1024^2 of each surface, 16 px apart.
const CROP: usize = 1024;
const GAP: usize = 16;

/// `texture` (`side x side`) repeated plainly over `w x h`.
pub(super) fn tile_plainly(texture: &[f32], side: usize, w: usize, h: usize) -> Vec<f32> {
    (0..h).flat_map(|y| (0..w).map(move |x| texture[(y % side) * side + x % side])).collect()
}

pub(super) fn showcase(ctx: &mut Ctx) -> Result<(), CliError> {
    let spec = perlin_fractal(FractalMode::Fbm)?;
    let t = TILING;
    let side = t.map_side() as usize;
    let map = render_map(&Field::new(&spec, &Addressing::WangMap(t))?, &t, RenderPath::Optimized, None);
    let mapping = TileMapping::new(&MappingSpec::Pcg, t.colors, spec.seed)?;
    let wang = WangSampler::new(&map, 1, &t, &mapping)?.region(0, 0, W, H);
    let periodic = Field::new(&spec, &Addressing::Periodic { period: side as u32 })?;
    let texture = render_region(&periodic, 0, 0, side, side, RenderPath::Optimized, None);
    let tiled = tile_plainly(&texture, side, W, H);

    // The repetition index (docs/analysis.md) beyond twice the first octave's cell.
    let feature = 2.0 * spec.cell_size as f64;
    let imgs = [ImageRef::new(&tiled, W, H)?, ImageRef::new(&wang, W, H)?];
    let reps = repetition_indices(&imgs, RepetitionParams::half_window(W, H, feature))?;
    let rep = |i: usize| format!("{:.3} at offset ({}, {})", reps[i].index, reps[i].offset.0, reps[i].offset.1);

    let (ws, ps) = (Shown::measured(&wang)?, Shown::measured(&tiled)?);
    let (wang_px, tiled_px) = (ws.grey8(&wang), ps.grey8(&tiled));
    let wang_rel = ctx.png_grey("showcase/fbm-wang-plane.png", W, H, &wang_px)?;
    let tiled_rel = ctx.png_grey("showcase/fbm-periodic-tiled.png", W, H, &tiled_px)?;
    ctx.png_grey("readme/fbm-wang-plane.png", W, H, &wang_px)?;
    let (pair, pw) = side_by_side(
        &[(&crop(&tiled_px, W, 1, (0, 0), (CROP, CROP)), CROP), (&crop(&wang_px, W, 1, (0, 0), (CROP, CROP)), CROP)],
        CROP,
        1,
        GAP,
    );
    ctx.png_grey("readme/equal-memory.png", pw, CROP, &pair)?;

    let mib = (side * side * 4) as f64 / 1048576.0;
    let octaves = spec.fractal.octaves;
    let mut sec = Section::new(
        "The plane at a glance",
        &format!(
            "Perlin fBm ({octaves} octaves from {} px, gain {}, seed {}) over {W}x{H} pixels, from {side}x{side} \
             float32 texels ({mib} MiB) either way. Left: a periodic texture of the fBm repeated plainly, \
             {} x {} copies. Right: the Wang map of the same fBm, 16 tiles of {} px, laid by the pcg hash. The \
             repetition index is the highest correlation of the surface with a shifted copy of itself (offsets of \
             at least {feature} px, up to half the surface each way; 1 = an exact repeat; docs/analysis.md).",
            spec.cell_size,
            spec.fractal.gain,
            spec.seed,
            W / side,
            H / side,
            t.tile_size
        ),
    );
    sec.side_by_side(&[
        (
            &tiled_rel,
            &format!("periodic texture, {side}x{side}, repeated plainly: repetition index {}; {}", rep(0), ps.note()),
        ),
        (
            &wang_rel,
            &format!("Wang map, {side}x{side} (16 tiles), laid by pcg: repetition index {}; {}", rep(1), ws.note()),
        ),
    ]);
    sec.html(&viewer_link(&spec, &t));
    ctx.gallery.push(sec);
    note(ctx, "plane at a glance", "repetition index: periodic fBm texture repeated", rep(0), "1 MiB");
    note(ctx, "plane at a glance", "repetition index: fBm Wang plane, 16 tiles, pcg", rep(1), "1 MiB");
    Ok(())
}

/// A link to the browser viewer (`wangnoise view`, docs/viewer.md) showing this fBm: the same
/// pair, panned and zoomed live, every parameter at hand.
fn viewer_link(spec: &wangnoise::NoiseSpec, t: &wangnoise::TilingSpec) -> String {
    let url = format!(
        "http://127.0.0.1:8765/?noise={}&cell_size={}&seed={}&fractal=fbm&octaves={}&gain={}&colors={}&tile_size={}&mapping=pcg",
        spec.noise.name(),
        spec.cell_size,
        spec.seed,
        spec.fractal.octaves,
        spec.fractal.gain,
        t.colors,
        t.tile_size
    );
    format!(
        "<p class=\"viewer\">Pan and zoom over this pair live, with every parameter at hand: start the \
         browser viewer with <code>wangnoise view</code> (build it once with <code>./scripts/build-web.sh</code>), \
         then open <a href=\"{url}\">these parameters in the viewer</a> (docs/viewer.md).</p>",
        url = url.replace('&', "&amp;")
    )
}
