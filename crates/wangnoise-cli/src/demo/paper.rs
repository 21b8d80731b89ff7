//! The paper reproduced from this project's own code: Tables 1 and 2 (periodograms and
//! histograms of four noises with and without tiling, §7.1), Fig. 6 (tile patterns of every
//! mapping), Fig. 7 (textures composed from recipes, §6), Fig. 8 (plain tiling against Wang
//! tiling at equal memory and at the paper's quarter, with the repetition index of every
//! surface), and a table of every number on the page. Definitions: `docs/analysis.md`.

use super::gallery::Section;
use super::picture::{crop, side_by_side, Shown};
use super::showcase::tile_plainly;
use super::{nominal, note, Ctx, TILING};
use crate::analyze::{histogram_svg, radial_svg};
use crate::output::{write_map_files, EDGE_PALETTE};
use crate::CliError;
use wangnoise::analysis::picture::{abs_quantile, bars_rgb, grey, signed_rgb, zoom_centre};
use wangnoise::analysis::{
    autocorrelations, luma, repetition_in, seam_stats, Autocorrelation, DiffNorm, Histogram, ImageRef, Periodogram,
    RepetitionParams, Window,
};
use wangnoise::compose::Target;
use wangnoise::field::{Addressing, Field, Fractal, FractalMode, NoiseKind, NoiseSpec, RenderPath, TilingSpec};
use wangnoise::raster::{render_map, render_region, WangSampler};
use wangnoise::tiling::pattern::{chi_square_quantile, chi_square_uniform, measure_period, tile_counts};
use wangnoise::tiling::{MappingSpec, TileKind, TileMapping, WeiLayout};
use wangnoise_io::{Format, ValueRange};

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// A table of images: a header row, then rows of `(label, [(src, title)])`.
fn image_grid(head: &[&str], rows: &[(String, Vec<(String, String)>)], width: u32) -> String {
    let mut h = String::from("<table style=\"border-collapse:collapse\"><tr><th></th>");
    for c in head {
        h.push_str(&format!("<th style=\"font-weight:normal;font-size:0.85em\">{}</th>", esc(c)));
    }
    h.push_str("</tr>");
    for (label, cells) in rows {
        h.push_str(&format!("<tr><th style=\"text-align:right;font-size:0.85em\">{}</th>", esc(label)));
        for (src, title) in cells {
            h.push_str(&format!(
                "<td style=\"padding:2px;border:none\"><a href=\"{0}\"><img src=\"{0}\" title=\"{1}\" \
                 style=\"width:{width}px;image-rendering:pixelated;border:1px solid #ccc\"></a></td>",
                esc(src),
                esc(title)
            ));
        }
        h.push_str("</tr>");
    }
    h.push_str("</table>");
    h
}

/// Inline SVG plots side by side.
fn plots(svgs: &[String]) -> String {
    let mut h = String::from("<div style=\"display:flex;flex-wrap:wrap;gap:8px;margin:8px 0\">");
    for s in svgs {
        h.push_str(&format!("<div style=\"border:1px solid #ddd\">{s}</div>"));
    }
    h.push_str("</div>");
    h
}

/// Periodogram values on a log scale shared by several pictures: `log10(v / peak)` from
/// `-decades` (black) to 0 (white).
fn log_picture(values: &[f64], peak: f64, decades: f64) -> Vec<u8> {
    let l: Vec<f32> =
        values.iter().map(|&v| ((v / peak).max(1e-300).log10() / decades + 1.0).clamp(0.0, 1.0) as f32).collect();
    grey(&l)
}

/// The four noises of the paper's Tables 1 and 2.
const TABLE_NOISES: [(&str, &str); 4] = [
    ("perlin", "(1) Perlin noise"),
    ("gabor", "(2) anisotropic Gabor noise"),
    ("gabor-isotropic", "(3) isotropic Gabor noise"),
    ("better-gradient", "(4) better gradient noise"),
];

/// Histogram bins of Table 2.
const BINS: usize = 128;
const DECADES: f64 = 8.0;

/// Tables 1 and 2 of the paper: periodograms (no tiling, zoom, Wang map, zoom, difference) and
/// histograms (no tiling, Wang map, and the difference under three normalisations) of four
/// noises, with the distances between them.
pub(super) fn tables(ctx: &mut Ctx) -> Result<(), CliError> {
    let t = TILING;
    let side = t.map_side() as usize;
    let mut t1_rows = Vec::new();
    let mut t2_rows = Vec::new();
    let mut radial_plots = Vec::new();
    let mut hist_plots = Vec::new();
    let mut numbers = Vec::new();
    for (name, label) in TABLE_NOISES {
        let spec = NoiseSpec::new(NoiseKind::by_name(name)?, 16, 7);
        let unb =
            render_region(&Field::new(&spec, &Addressing::Unbounded)?, 0, 0, side, side, RenderPath::Optimized, None);
        let map = render_map(&Field::new(&spec, &Addressing::WangMap(t))?, &t, RenderPath::Optimized, None);
        let pu = Periodogram::new(ImageRef::new(&unb, side, side)?, Window::Hann);
        let pm = Periodogram::new(ImageRef::new(&map, side, side)?, Window::Hann);
        let (cu, cm) = (pu.centred(), pm.centred());
        let peak = cu.iter().chain(&cm).cloned().fold(0.0, f64::max);
        let diff = pm.difference(&pu)?;
        let pics = [
            ("periodogram-unbounded", log_picture(&cu, peak, DECADES), "(a) no tiling"),
            (
                "periodogram-unbounded-zoom",
                log_picture(&zoom_centre(&cu, side, side, 4), peak, DECADES),
                "(b) zoom of (a)",
            ),
            ("periodogram-map", log_picture(&cm, peak, DECADES), "(c) Wang tile texture map"),
            ("periodogram-map-zoom", log_picture(&zoom_centre(&cm, side, side, 4), peak, DECADES), "(d) zoom of (c)"),
            ("periodogram-diff", signed_rgb(&diff, abs_quantile(&diff, 0.999)), "(e) difference (c) - (a)"),
        ];
        let mut cells = Vec::new();
        for (file, rgb, title) in pics {
            let rel = ctx.png_rgb(&format!("tables/{name}-{file}.png"), side, side, &rgb)?;
            cells.push((rel, format!("{label}: {title}")));
        }
        t1_rows.push((label.to_string(), cells));

        let (hu, hm) = Histogram::pair(&unb, &map, BINS)?;
        let top = hu.probabilities().iter().chain(&hm.probabilities()).cloned().fold(0.0, f64::max);
        let scaled = |h: &Histogram| h.probabilities().iter().map(|p| p / top).collect::<Vec<f64>>();
        let mut cells = Vec::new();
        let bar_w = 3;
        for (file, values, signed, title) in [
            ("histogram-unbounded", scaled(&hu), false, "(a) no tiling".to_string()),
            ("histogram-map", scaled(&hm), false, "(b) Wang tile texture map".to_string()),
            ("histogram-diff", hm.difference(&hu, DiffNorm::LargestBin)?, true, "(c) difference / largest bin".into()),
            (
                "histogram-diff-normalized",
                hm.difference(&hu, DiffNorm::LargestDifference)?,
                true,
                "(d) normalized difference".into(),
            ),
            (
                "histogram-diff-per-bin",
                hm.difference(&hu, DiffNorm::PerBin)?,
                true,
                "(e) difference normalized per bin".into(),
            ),
        ] {
            let rgb = bars_rgb(&values, bar_w, 128, signed);
            let rel = ctx.png_rgb(&format!("tables/{name}-{file}.png"), BINS * bar_w, 128, &rgb)?;
            cells.push((rel, format!("{label}: {title}")));
        }
        t2_rows.push((label.to_string(), cells));

        let (ru, rm) = (pu.radial(), pm.radial());
        radial_plots.push(radial_svg(&format!("{label}: radial spectra"), &[("no tiling", &ru), ("Wang map", &rm)]));
        hist_plots.push(histogram_svg(&format!("{label}: histograms"), &[("no tiling", &hu), ("Wang map", &hm)]));
        let l2 = rm.relative_l2(&ru)?;
        let floor = ru.expected_sampling_l2(1);
        let db = rm.log_distance_db(&ru, 1e-10)?;
        let tv = hm.total_variation(&hu)?;
        let std = |p: &Periodogram| (p.total() / (side * side) as f64).sqrt();
        // Seams of a plane laid from the map (invariant 2).
        let mapping = TileMapping::new(&MappingSpec::Pcg, t.colors, 7)?;
        let plane = WangSampler::new(&map, 1, &t, &mapping)?.region(0, 0, 8 * 128, 4 * 128);
        let seams = seam_stats(ImageRef::new(&plane, 8 * 128, 4 * 128)?, 128, 0, 0)?;
        numbers.push(vec![
            label.to_string(),
            format!("{l2:.3}"),
            format!("{floor:.3}"),
            format!("{db:.2}"),
            format!("{tv:.4}"),
            format!("{:.3} / {:.3}", std(&pu), std(&pm)),
            format!("{:.3} / {:.3}", seams.mean_ratio(), seams.max_ratio()),
        ]);
        let fig = "Tables 1-2";
        note(
            ctx,
            fig,
            &format!("{name}: radial spectra, relative L2 (map vs no tiling)"),
            format!("{l2:.4}"),
            "Hann window",
        );
        note(ctx, fig, &format!("{name}: sampling floor of that L2"), format!("{floor:.4}"), "two independent images");
        note(
            ctx,
            fig,
            &format!("{name}: log-spectral distance"),
            format!("{db:.3} dB"),
            "rings above 1e-10 of the peak",
        );
        note(ctx, fig, &format!("{name}: histogram total variation"), format!("{tv:.4}"), &format!("{BINS} bins"));
        note(
            ctx,
            fig,
            &format!("{name}: seams of a plane from the map, mean / max jump ratio"),
            format!("{:.3} / {:.3}", seams.mean_ratio(), seams.max_ratio()),
            "1 = seamless",
        );
    }

    let mut s1 = Section::new(
        "Table 1: periodograms",
        "Periodograms (squared magnitude of the FFT, log scale over 8 decades, DC in the middle) of 512x512 images \
         of each noise, cell size 16, seed 7: (a) without tiling, (b) its middle quarter magnified 4x, (c) the Wang \
         tile texture map (16 tiles of 128 px), (d) its middle magnified, (e) the linear difference (c) - (a), \
         orange where the map has more power, blue where less, saturating at the 99.9th percentile of |difference| \
         (\"enhanced for better visibility\"). Both images are tapered by a Hann window, so that the unbounded \
         crop, which is not periodic, does not gain a cross along the axes that the map (seamless on its torus) \
         lacks. As in the paper, the spectra keep their shape; the map's is clumpier.",
    );
    s1.html(&image_grid(&["(a) no tiling", "(b) zoom", "(c) Wang map", "(d) zoom", "(e) difference"], &t1_rows, 150));
    s1.html("<p>Radially averaged spectra (mean periodogram value in rings of equal frequency):</p>");
    s1.html(&plots(&radial_plots));
    s1.table_header(&[
        "noise",
        "radial spectra: relative L2 (map vs no tiling)",
        "sampling floor of that L2",
        "log-spectral distance (dB)",
        "histogram total variation",
        "std: no tiling / map",
        "plane seams: mean / max jump ratio",
    ]);
    for r in &numbers {
        s1.row(r);
    }
    ctx.gallery.push(s1);

    let mut s2 = Section::new(
        "Table 2: histograms",
        "Value histograms (128 bins over the range both images span) of the same images: (a) without tiling, \
         (b) the Wang map, both scaled to the larger's highest bin; (c) the difference (b) - (a) divided by the \
         largest bin of either, (d) the difference normalised by its own largest magnitude, (e) the difference \
         normalised per bin by the larger of its two counts. Orange: the map has more pixels in the bin; blue: \
         fewer. As in the paper, per-bin differences are largest where values are rarest, normalised ones near \
         the middle, and the shapes nearly agree.",
    );
    s2.html(&image_grid(
        &["(a) no tiling", "(b) Wang map", "(c) difference", "(d) normalized difference", "(e) normalized per bin"],
        &t2_rows,
        190,
    ));
    s2.html(&plots(&hist_plots));
    ctx.gallery.push(s2);
    Ok(())
}

/// The paper's Fig. 6: 128 x 64 tiles per mapping, each tile colored by its place in the map,
/// with each mapping's tile-frequency chi-square and measured period.
pub(super) fn fig6(ctx: &mut Ctx) -> Result<(), CliError> {
    let (tw, th, px) = (128usize, 64usize, 4usize);
    let df = 15.0;
    let mut sec = Section::new(
        "Fig. 6: tile patterns",
        &format!(
            "128 x 64 tiles per mapping, each drawn as 4x4 pixels colored by its map position (16 tiles, 16 \
             colors): (a) stochastic (Cohen et al. 2003, a 256x256 torus), (b) permutation table of 32 and (c) of \
             64 entries (Wei 2004), (d) the BBS hash with offset K = 3 and modulus N = 201 (Kirillov 2018, §5), (e) \
             MD5, and this project's default, pcg3d. Chi-square of the tile frequencies over the window, {df} \
             degrees of freedom (p = 0.001 at {:.1}), and the period measured as the smallest shift (up to 300 \
             tiles) that maps a 16x16 window of the pattern onto itself.",
            chi_square_quantile(df, 3.09)
        ),
    );
    sec.table_header(&["mapping", "chi-square (128x64 tiles)", "documented period (x, y)", "measured period (x, y)"]);
    let layout = WeiLayout::new(2)?;
    for (spec, label) in [
        ("stochastic", "(a) stochastic"),
        ("perm:32", "(b) permutation table, 32 entries"),
        ("perm:64", "(c) permutation table, 64 entries"),
        ("bbs:3:201", "(d) BBS hash, K = 3, N = 201"),
        ("md5", "(e) MD5 hash"),
        ("pcg", "pcg3d hash (default)"),
    ] {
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
        let documented = m.period().map_or("none below 2^32".to_string(), |(x, y)| format!("{x}, {y}"));
        sec.figure(&rel, &format!("{label} ({mspec})"));
        let measured = format!("{}, {}", show(pxm), show(pym));
        sec.row(&[mspec.to_string(), format!("{chi:.1}"), documented.clone(), measured.clone()]);
        note(ctx, "Fig. 6", &format!("{mspec}: tile-frequency chi-square"), format!("{chi:.1}"), "15 dof, 8192 tiles");
        note(ctx, "Fig. 6", &format!("{mspec}: measured period"), measured, &format!("documented {documented}"));
    }
    ctx.gallery.push(sec);
    Ok(())
}

/// The built-in recipes (`crate::recipe::BUILTIN`) and their captions.
const RECIPES: [(&str, &str); 3] =
    [("marble", "(a) marble"), ("bricks", "(b) brick wall"), ("cobblestone", "(c) cobblestone")];

/// The side of each texture's square in the README's picture (4 x 4 tiles).
const README_CROP: usize = 512;

/// An RGB buffer in `[0, 1]` as 8-bit.
fn rgb8(data: &[f32]) -> Vec<u8> {
    data.iter().map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as u8).collect()
}

/// The paper's Fig. 7: textures composed from recipes, each a Wang map, beside the plane laid
/// from it.
pub(super) fn fig7(ctx: &mut Ctx) -> Result<(), CliError> {
    let mut sec = Section::new(
        "Fig. 7: textures from recipes",
        "Wang maps composed of maps that share one layout (§6): every operation is pixelwise and every periodic \
         pattern's period divides the tile size, so the result is itself a Wang map. For each texture: a plane of \
         16x8 tiles (2048x1024 pixels) laid from its map by the pcg mapping; below it, the 512x512 map (16-bit \
         RGB PNG with its sidecar, written by the same code as `wangnoise generate --recipe`) and the same recipe \
         evaluated without tiling. The table \
         checks invariant 1 (the map read through the mapping against the recipe evaluated directly on the plane, \
         over 4x3 tiles) and invariant 2 (seams of the plane's luma).",
    );
    sec.table_header(&["texture", "max |map via mapping - direct plane|", "seams: mean / max jump ratio", "noises"]);
    let mut crops = Vec::new();
    for (name, label) in RECIPES {
        let text = crate::recipe::builtin(name).ok_or_else(|| CliError(format!("no built-in recipe {name}")))?;
        let c = crate::recipe::parse(text, &format!("recipes/{name}.toml"))?;
        let t = c.tiling();
        let side = t.map_side() as usize;
        let map = c.evaluate(Target::Map)?;
        let (lo, hi) = c.range();
        let map_rel = format!("textures/{name}.png");
        crate::recipe::write(&ctx.path(&map_rel), &c, map.clone(), Format::Png16, ValueRange::new(lo, hi)?)?;
        let s = t.tile_size as usize;
        let mapping = TileMapping::new(&MappingSpec::Pcg, t.colors, 5)?;
        let sampler = WangSampler::new(&map.data, 3, &t, &mapping)?;
        let (pw, ph) = (16 * s, 8 * s);
        let plane = sampler.region(0, 0, pw, ph);
        let plane_rgb = rgb8(&plane);
        let plane_rel = ctx.png_rgb(&format!("textures/{name}-plane.png"), pw, ph, &plane_rgb)?;
        crops.push(crop(&plane_rgb, pw, 3, (0, 0), (README_CROP, README_CROP)));
        let unb = c.evaluate(Target::Unbounded { x0: 0, y0: 0, width: side, height: side })?;
        let unb_rel = ctx.png_rgb(&format!("textures/{name}-unbounded.png"), side, side, &rgb8(&unb.data))?;
        // Invariant 1 over 4x3 tiles straddling the origin.
        let (x0, y0, w, h) = (-2 * s as i64, -(s as i64), 4 * s, 3 * s);
        let direct = c.evaluate(Target::Plane { mapping: &mapping, x0, y0, width: w, height: h })?;
        let read = sampler.region(x0, y0, w, h);
        let max_diff = read.iter().zip(&direct.data).map(|(a, b)| (a - b).abs()).fold(0.0f32, f32::max);
        let l = luma(&plane);
        let seams = seam_stats(ImageRef::new(&l, pw, ph)?, s, 0, 0)?;
        let noises: Vec<String> =
            c.noise_specs().map(|(n, spec, _)| format!("{n}: {} {} px", spec.noise.name(), spec.cell_size)).collect();
        sec.wide_figure(
            &plane_rel,
            &format!("{label}: 16x8 tiles of the plane, laid by pcg from the 512x512 map of 16 tiles below"),
        );
        sec.html(&image_grid(
            &["Wang map (16 tiles)", "without tiling"],
            &[(
                label.to_string(),
                vec![
                    (map_rel.clone(), format!("{label}: map (sidecar textures/{name}.json)")),
                    (unb_rel, format!("{label}: without tiling")),
                ],
            )],
            300,
        ));
        sec.html(&format!(
            "<details><summary>{} recipe (recipes/{name}.toml)</summary><pre>{}</pre></details>",
            esc(label),
            esc(text)
        ));
        sec.row(&[
            label.to_string(),
            format!("{max_diff}"),
            format!("{:.3} / {:.3}", seams.mean_ratio(), seams.max_ratio()),
            noises.join("; "),
        ]);
        note(
            ctx,
            "Fig. 7",
            &format!("{name}: max |map via mapping - direct plane|"),
            format!("{max_diff}"),
            "invariant 1",
        );
        note(
            ctx,
            "Fig. 7",
            &format!("{name}: plane seams, mean / max jump ratio"),
            format!("{:.3} / {:.3}", seams.mean_ratio(), seams.max_ratio()),
            "invariant 2, luma",
        );
    }
    // The README's picture of the three: the top-left corner of each plane, side by side.
    let parts: Vec<(&[u8], usize)> = crops.iter().map(|c| (c.as_slice(), README_CROP)).collect();
    let (rgb, w) = side_by_side(&parts, README_CROP, 3, 16);
    ctx.png_rgb("readme/textures.png", w, README_CROP, &rgb)?;
    ctx.gallery.push(sec);
    Ok(())
}

/// An autocorrelation reduced 4x by keeping, in each 4x4 block, the value of largest magnitude
/// (so that single-offset peaks survive), colored orange/blue with `|r| >= 0.35` saturated.
fn acf_picture(ctx: &Ctx, rel: &str, acf: &Autocorrelation) -> Result<String, CliError> {
    let f = 4;
    let (w, h) = (acf.width(), acf.height());
    let (pw, ph) = (w.div_ceil(f), h.div_ceil(f));
    let mut v = vec![0.0f64; pw * ph];
    for y in 0..h {
        for x in 0..w {
            let r = acf.r[y * w + x];
            let o = &mut v[(y / f) * pw + x / f];
            if r.is_finite() && r.abs() > o.abs() {
                *o = r;
            }
        }
    }
    ctx.png_rgb(rel, pw, ph, &signed_rgb(&v, 0.35))
}

/// The feature size of Fig. 8's fBm: twice its first octave's cell.
const FEATURE: f64 = 32.0;

/// The paper's Fig. 8: a 512^2 map of 16 tiles laid by the hash beside a periodic texture
/// tiled plainly over the same 2048 x 1024 area: a 512^2 one (equal memory) in the pictures, and
/// in the table also the paper's 1024^2 one (four times the memory). With the repetition index
/// of every surface, of the map under every mapping, and of maps with more colors at (at most)
/// equal memory.
pub(super) fn fig8(ctx: &mut Ctx) -> Result<(), CliError> {
    let mut spec = NoiseSpec::new(NoiseKind::by_name("perlin")?, 16, 11);
    spec.fractal = Fractal { mode: FractalMode::Fbm, octaves: 4, lacunarity: 2, gain: 0.5 };
    let range = nominal(&spec)?;
    let (w, h) = (2048usize, 1024usize);

    let tiled_by = |side: usize| -> Result<Vec<f32>, CliError> {
        let periodic = Field::new(&spec, &Addressing::Periodic { period: side as u32 })?;
        let texture = render_region(&periodic, 0, 0, side, side, RenderPath::Optimized, None);
        Ok(tile_plainly(&texture, side, w, h))
    };
    let tiled = tiled_by(512)?;
    let tiled_shown = Shown::measured(&tiled)?;
    let periodic_rel = ctx.png_grey("fig8/periodic-tiled.png", w, h, &tiled_shown.grey8(&tiled))?;

    let t = TILING;
    let map = render_map(&Field::new(&spec, &Addressing::WangMap(t))?, &t, RenderPath::Optimized, None);
    write_map_files(&ctx.path("fig8/wang-map.png"), map.clone(), &spec, &t, 0, Format::Png16, range)?;
    let plane_of = |m: &[f32], t: &TilingSpec, mapping: &str| -> Result<Vec<f32>, CliError> {
        let mapping = TileMapping::new(&mapping.parse()?, t.colors, 1)?;
        Ok(WangSampler::new(m, 1, t, &mapping)?.region(0, 0, w, h))
    };
    let wang = plane_of(&map, &t, "pcg")?;
    let wang_shown = Shown::measured(&wang)?;
    let wang_rel = ctx.png_grey("fig8/wang-plane.png", w, h, &wang_shown.grey8(&wang))?;

    // Every surface whose repetition index the table reports, all 2048 x 1024.
    let mb = |side: u64| format!("{:.2} MiB ({side}x{side})", (side * side * 4) as f64 / 1048576.0);
    let mut surfaces: Vec<(String, String, Vec<f32>)> = vec![
        ("plain tiling of a 512x512 periodic texture (equal memory)".into(), mb(512), tiled),
        ("Wang tiling, K = 2, 16 tiles of 128 px, pcg".into(), mb(512), wang),
        ("plain tiling of a 1024x1024 periodic texture".into(), mb(1024), tiled_by(1024)?),
    ];
    for m in ["md5", "perm:32", "perm:64", "bbs", "stochastic"] {
        surfaces.push((format!("Wang tiling, K = 2, 16 tiles of 128 px, {m}"), mb(512), plane_of(&map, &t, m)?));
    }
    // Edge and corner tiles against memory (issue 16): the same sizes for both kinds.
    // Then tile variants (V copies of the tile set, a map V times as wide).
    let sets = [
        (TileKind::Edge, 3u32, 48u32, 1u32, "more colors"),
        (TileKind::Edge, 4, 32, 1, "more colors"),
        (TileKind::Edge, 2, 64, 1, "smaller tiles"),
        (TileKind::Corner, 2, 128, 1, "corner tiles"),
        (TileKind::Corner, 3, 48, 1, "corner tiles"),
        (TileKind::Corner, 2, 64, 1, "corner tiles, smaller"),
        (TileKind::Edge, 2, 256, 1, "4x the memory"),
        (TileKind::Corner, 2, 256, 1, "corner tiles, 4x the memory"),
        (TileKind::Edge, 3, 112, 1, "4x the memory"),
        (TileKind::Corner, 3, 112, 1, "corner tiles, 4x the memory"),
        (TileKind::Edge, 2, 128, 2, "2 variants"),
        (TileKind::Edge, 2, 128, 4, "4 variants"),
        (TileKind::Corner, 2, 128, 2, "corner tiles, 2 variants"),
        (TileKind::Corner, 2, 128, 4, "corner tiles, 4 variants"),
        (TileKind::Corner, 3, 48, 2, "corner tiles, 2 variants"),
        (TileKind::Corner, 3, 48, 4, "corner tiles, 4 variants"),
    ];
    for (kind, k, s, variants, why) in sets {
        let tk = TilingSpec { colors: k, tile_size: s, band: None, kind, variants };
        let mk = render_map(&Field::new(&spec, &Addressing::WangMap(tk))?, &tk, RenderPath::Optimized, None);
        let n = variants * k * k * k * k;
        let (mw, mh) = (tk.map_width(), tk.map_side());
        surfaces.push((
            format!("Wang tiling, {kind} tiles, K = {k}, {n} tiles of {s} px, pcg ({why})"),
            format!("{:.2} MiB ({mw}x{mh})", (mw * mh * 4) as f64 / 1048576.0),
            plane_of(&mk, &tk, "pcg")?,
        ));
    }
    let unb = render_region(&Field::new(&spec, &Addressing::Unbounded)?, 0, 0, w, h, RenderPath::Optimized, None);
    surfaces.push(("no tiling (the unbounded noise itself)".into(), "none (evaluated)".into(), unb));

    let params = RepetitionParams::half_window(w, h, FEATURE);
    let imgs: Vec<ImageRef> = surfaces.iter().map(|s| ImageRef::new(&s.2, w, h)).collect::<Result<_, _>>()?;
    let acfs = autocorrelations(&imgs, params.max_dx, params.max_dy)?;
    let reps = acfs.iter().map(|a| repetition_in(a, w, h, params)).collect::<Result<Vec<_>, _>>()?;
    // The look of every surface: its autocorrelation over the window, four of them named and
    // shown large, all of them as thumbnails beside the table.
    let at = |label: &str| surfaces.iter().position(|s| s.0.contains(label)).expect("listed");
    let named = [
        (0, "periodic"),
        (1, "wang"),
        (at("corner tiles, K = 2, 16 tiles of 128 px, pcg (corner tiles)"), "corner"),
        (at("corner tiles, K = 3, 81 tiles of 48 px, pcg (corner tiles)"), "corner3"),
        (at("corner tiles, K = 3, 81 tiles of 112 px"), "corner3-112"),
        (at("no tiling"), "unbounded"),
    ];
    let mut acf_rels = Vec::with_capacity(acfs.len());
    for (i, a) in acfs.iter().enumerate() {
        let name = named.iter().find(|n| n.0 == i).map_or(format!("{i:02}"), |n| n.1.to_string());
        acf_rels.push(acf_picture(ctx, &format!("fig8/autocorrelation-{name}.png"), a)?);
    }
    let [acf_periodic, acf_wang, acf_corner, acf_corner3, acf_corner3_112, _] = named.map(|n| acf_rels[n.0].clone());

    let mut sec = Section::new(
        "Fig. 8: equal area, equal memory, and how repetitive each surface looks",
        &format!(
            "Perlin fBm, 4 octaves from 16 px, seed 11, over {w}x{h} pixels. Top: a 512x512 periodic texture of it \
             (1 MiB as float32) repeated plainly, {} x {} copies. Bottom: a 512x512 Wang map of it (1 MiB) of 16 \
             tiles of 128x128 laid by the pcg hash. The table adds the paper's comparison, a 1024x1024 periodic \
             texture (4 MiB) repeated 2 x 1 times, and other mappings and tile sets. The repetition index \
             (docs/analysis.md) is the highest \
             Pearson correlation between the surface and a copy of itself shifted by an offset of at least {FEATURE} \
             px (twice the largest cell), |dx| <= {} and |dy| <= {}, with the offset where it occurs; 1 means an \
             exact repeat. Below: the autocorrelation r(dx, dy) over that window (orange positive, blue negative, \
             offset 0 in the middle, |r| >= 0.35 saturated, each pixel the strongest of 4x4 offsets) of both \
             surfaces: plain tiling peaks (r = 1) at every multiple of 512 px in x and y; Wang tiling shows a \
             faint grid at multiples of the tile size, and so do corner tiles of two colors (each tile \
             vertex matches another with probability 1/2); corner tiles of three colors (81 tiles of 48 px) \
             keep a faint fine grid at their 48-px period (peaks near 0.1, the index a third of the edge \
             tiles' of the same size), and with 112-px tiles (3.88 MiB) no grid is left to see: their \
             autocorrelation looks like the unbounded noise's. Tile variants (the table's last rows: V copies of the tile set, V times \
             the memory) share their edges and corners, so they lower the repetition of large tiles and not of \
             small ones, whose content is mostly edges.",
            w / 512,
            h / 512,
            params.max_dx,
            params.max_dy
        ),
    );
    sec.wide_figure(
        &periodic_rel,
        &format!(
            "plain tiling of a 512x512 periodic texture (1 MiB): repetition index {:.3} at offset ({}, {}); {}",
            reps[0].index,
            reps[0].offset.0,
            reps[0].offset.1,
            tiled_shown.note()
        ),
    );
    sec.wide_figure(
        &wang_rel,
        &format!(
            "Wang tiling of a 512x512 map (1 MiB, fig8/wang-map.png, 16 tiles, pcg mapping): repetition index {:.3} \
             at offset ({}, {}); {}",
            reps[1].index,
            reps[1].offset.0,
            reps[1].offset.1,
            wang_shown.note()
        ),
    );
    sec.html(&image_grid(
        &[
            "autocorrelation, plain tiling",
            "autocorrelation, Wang tiling",
            "autocorrelation, corner tiles K = 2",
            "autocorrelation, corner tiles K = 3",
            "autocorrelation, corner tiles K = 3, 112 px",
        ],
        &[(
            "r(dx, dy)".into(),
            vec![
                (acf_periodic, "plain tiling".into()),
                (acf_wang, "Wang tiling (pcg)".into()),
                (acf_corner, "corner tiles, K = 2, 1 MiB (pcg)".into()),
                (acf_corner3, "corner tiles, K = 3, 0.71 MiB (pcg)".into()),
                (acf_corner3_112, "corner tiles, K = 3, 112-px tiles, 3.88 MiB (pcg)".into()),
            ],
        )],
        380,
    ));
    let thumbs: Vec<(String, String)> = (surfaces.iter().zip(&reps).zip(acf_rels))
        .map(|(((label, memory, _), r), rel)| (rel, format!("{label}; {memory}; repetition index {:.3}", r.index)))
        .collect();
    sec.html("<p>The autocorrelation of every surface in the table below, in its order (same window and colors):</p>");
    sec.thumbnails(&thumbs);
    sec.table_header(&["surface (2048x1024)", "texture memory (float32)", "repetition index", "at offset (dx, dy)"]);
    for ((label, memory, _), r) in surfaces.iter().zip(&reps) {
        let at = format!("({}, {})", r.offset.0, r.offset.1);
        sec.row(&[label.clone(), memory.clone(), format!("{:.4}", r.index), at.clone()]);
        note(ctx, "Fig. 8", &format!("repetition index: {label}"), format!("{:.4} at {at}", r.index), memory);
    }
    ctx.gallery.push(sec);
    Ok(())
}

/// The closing table: every number on the page.
pub(super) fn numbers(ctx: &mut Ctx) -> Result<(), CliError> {
    let mut sec = Section::new(
        "Every number",
        "Every number measured for this page, in the order computed (definitions: docs/analysis.md).",
    );
    sec.table_header(&["figure", "quantity", "value", "note"]);
    for r in std::mem::take(&mut ctx.numbers) {
        sec.row(&r);
    }
    ctx.gallery.push(sec);
    Ok(())
}
