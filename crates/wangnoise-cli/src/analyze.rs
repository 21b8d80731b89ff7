//! `wangnoise analyze`: periodogram, radial spectrum, histogram, seam statistics and the
//! repetition index of a map or a plane, and the differences against a second image (the
//! paper's §7.1, Tables 1 and 2). Definitions: `docs/analysis.md`.

use crate::args::{given, refuse_given, MappingArgs, MAPPING_FLAGS};
use crate::plot::{self, Series};
use crate::CliError;
use clap::{Args, ValueEnum};
use serde_json::json;
use std::path::{Path, PathBuf};
use wangnoise::analysis::picture::{abs_quantile, bars_rgb, grey, log_scaled, signed_rgb, zoom_centre};
use wangnoise::analysis::{
    autocorrelation, luma, repetition_in, seam_stats, DiffNorm, Histogram, ImageRef, Periodogram, RadialSpectrum,
    RepetitionParams, SeamStats, Window,
};
use wangnoise::field::TilingSpec;
use wangnoise::raster::{ChainSampler, MipChain, WangSampler};
use wangnoise_io::{Format, Sidecar, ValueRange};

#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum WindowArg {
    /// The image as it is, read as one period of a torus (a Wang map is seamless on its torus).
    None,
    /// A Hann taper on both axes: removes the cross an image that is not a torus gains.
    Hann,
}

#[derive(Debug, Args)]
#[command(after_help = "Examples:
  wangnoise generate perlin -o maps/perlin.png        # a map to analyse
  wangnoise plane perlin --tiles 4x4 -o plane.exr     # 512x512 of the plane, the map's size
  wangnoise analyze maps/perlin.json -o perlin-analysis
  wangnoise analyze maps/perlin.json --against plane.exr --window hann -o cmp
  wangnoise analyze plane.exr --tile-size 128 --feature 32 -o plane-analysis

Writes into the output folder: periodogram.png (log scale, DC in the middle) and
periodogram-zoom.png, radial.svg, histogram.svg, autocorrelation.png, report.json; with
--against also periodogram-diff.png and histogram-diff*.png (orange: input larger, blue:
smaller) and the distances between the two.")]
pub struct AnalyzeArgs {
    /// A map (its .json sidecar, or its image with the sidecar beside it) or a plane image
    /// (.png, .exr, .npy). RGB maps are analysed by their Rec. 709 luma.
    pub input: PathBuf,
    /// A second image of the same size to compare with (e.g. the same noise without tiling).
    #[arg(long)]
    pub against: Option<PathBuf>,
    /// Output folder (created if missing).
    #[arg(short, long, default_value = "analysis")]
    pub output: PathBuf,
    /// Histogram bins (over the range both images span).
    #[arg(long, default_value_t = 128)]
    pub bins: usize,
    /// Taper applied before the FFT.
    #[arg(long, value_enum, default_value_t = WindowArg::None)]
    pub window: WindowArg,
    /// Magnification of periodogram-zoom.png (the middle 1/ZOOM of the periodogram).
    #[arg(long, default_value_t = 4)]
    pub zoom: usize,
    /// Decades of the log scale of periodogram pictures.
    #[arg(long, default_value_t = 8.0)]
    pub decades: f64,
    /// Value range of a PNG without a sidecar, MIN,MAX.
    #[arg(long, default_value = "0,1", allow_hyphen_values = true)]
    pub range: String,
    #[command(flatten)]
    pub limit: crate::args::LimitArgs,
    /// Tile size of a plane image, for its seam statistics (a map's comes from its sidecar).
    #[arg(long)]
    pub tile_size: Option<u32>,
    /// For a map: the plane laid from it for seam statistics and the repetition index, WxH tiles.
    #[arg(long, default_value = "16x8")]
    pub plane_tiles: String,
    #[command(flatten)]
    pub mapping: MappingArgs,
    /// Repetition index: offsets shorter than this many pixels are left out [default: twice
    /// the map's cell size, else 32].
    #[arg(long)]
    pub feature: Option<f64>,
}

/// A single-channel image read for analysis.
pub struct Loaded {
    pub data: Vec<f32>,
    pub width: usize,
    pub height: usize,
    pub sidecar: Option<Sidecar>,
}

fn parse_range(s: &str) -> Result<ValueRange, CliError> {
    let bad = || CliError(format!("invalid --range '{s}': expected MIN,MAX, two numbers, e.g. -1,1"));
    let (a, b) = s.split_once(',').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
    Ok(ValueRange::new(a, b)?)
}

/// Whether `path` is read as a map: a sidecar, or an image with its sidecar beside it.
fn is_map(path: &Path) -> bool {
    let is_json = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("json"));
    is_json || wangnoise_io::sidecar_path_for(path).is_file()
}

/// Read a map (with its sidecar) or a plain image within `limit` bytes; 3 channels become luma.
pub fn load(path: &Path, range: ValueRange, limit: u64) -> Result<Loaded, CliError> {
    let (img, sidecar) = if is_map(path) {
        let m = wangnoise_io::read_map_within(path, limit)?;
        (m.image, Some(m.sidecar))
    } else {
        let format = Format::from_path(path)?;
        let img = match wangnoise_io::read_image_within(path, format, range, limit) {
            // A .png may hold 8-bit samples.
            Err(wangnoise_io::IoError::BadFile { problem, .. })
                if format == Format::Png16 && problem.contains("8-bit") =>
            {
                wangnoise_io::read_image_within(path, Format::Png8, range, limit)?
            }
            r => r?,
        };
        (img, None)
    };
    let data = if img.channels == 3 { luma(&img.data) } else { img.data };
    Ok(Loaded { data, width: img.width, height: img.height, sidecar })
}

/// Refuse an image whose spectra and correlations are undefined: non-finite or constant values.
fn check_values(data: &[f32], path: &Path) -> Result<(), CliError> {
    let bad = data.iter().filter(|v| !v.is_finite()).count();
    if bad > 0 {
        return Err(CliError(format!(
            "{}: {bad} of its {} values are NaN or infinite; analyze needs finite values",
            path.display(),
            data.len()
        )));
    }
    if data.iter().all(|&v| v == data[0]) {
        return Err(CliError(format!(
            "{}: every value is {}; a constant image has no spectrum, histogram spread or correlation to analyse",
            path.display(),
            data[0]
        )));
    }
    Ok(())
}

/// Peak bytes of the analysis of a `w x h` image (`images` of them with --against) and a
/// `sw x sh` surface for seams and the repetition index, read from files needing `read` bytes.
/// Bytes a pixel measured for each stage (docs/usage.md): the periodograms with their
/// complex FFT, pictures and difference; the padded complex autocorrelation of the surface.
pub fn estimate_bytes(read: u64, w: usize, h: usize, images: u64, sw: usize, sh: usize) -> u64 {
    const PER_IMAGE_PIXEL: u64 = 48;
    const PER_SURFACE_PIXEL: u64 = 64;
    let image = (w as u64 * h as u64).saturating_mul(PER_IMAGE_PIXEL).saturating_mul(images);
    let surface = (sw as u64 * sh as u64).saturating_mul(PER_SURFACE_PIXEL);
    read.saturating_add(image).saturating_add(surface)
}

fn write_png(dir: &Path, name: &str, w: usize, h: usize, rgb: &[u8]) -> Result<String, CliError> {
    wangnoise_io::write_png_rgb8(dir.join(name), w, h, rgb)?;
    Ok(name.to_string())
}

fn write_text(dir: &Path, name: &str, text: &str) -> Result<String, CliError> {
    wangnoise_io::write_text_atomic(dir.join(name), text)?;
    Ok(name.to_string())
}

/// The log-scaled picture of a periodogram and its zoomed middle.
pub fn periodogram_pictures(p: &Periodogram, decades: f64, zoom: usize) -> (Vec<u8>, Vec<u8>) {
    let l = log_scaled(&p.centred(), decades);
    let z = zoom_centre(&l, p.width, p.height, zoom);
    (grey(&l), grey(&z))
}

/// The signed picture of a periodogram difference, scaled to its 99.9th percentile.
pub fn difference_picture(d: &[f64]) -> Vec<u8> {
    signed_rgb(d, abs_quantile(d, 0.999))
}

/// Radial spectra as an SVG plot (log power against cycles per pixel).
pub fn radial_svg(title: &str, spectra: &[(&str, &RadialSpectrum)]) -> String {
    let series: Vec<Series> = spectra
        .iter()
        .enumerate()
        .map(|(i, (label, r))| Series {
            label: label.to_string(),
            color: plot::COLORS[i % plot::COLORS.len()],
            xs: r.freq[1..].to_vec(),
            ys: r.power[1..].to_vec(),
            steps: false,
        })
        .collect();
    plot::line_plot(title, "frequency (cycles per pixel)", "mean power", &series, true)
}

/// Histograms as an SVG plot (fraction of pixels per bin).
pub fn histogram_svg(title: &str, hists: &[(&str, &Histogram)]) -> String {
    let series: Vec<Series> = hists
        .iter()
        .enumerate()
        .map(|(i, (label, h))| Series {
            label: label.to_string(),
            color: plot::COLORS[i % plot::COLORS.len()],
            xs: h.centres(),
            ys: h.probabilities(),
            steps: true,
        })
        .collect();
    plot::line_plot(title, "value", "fraction of pixels", &series, false)
}

fn parse_tiles(s: &str) -> Result<(u32, u32), CliError> {
    let bad = || CliError(format!("invalid --plane-tiles '{s}': expected WxH, two whole numbers >= 1, e.g. 16x8"));
    let (a, b) = s.split_once('x').ok_or_else(bad)?;
    let (a, b): (u32, u32) = (a.trim().parse().map_err(|_| bad())?, b.trim().parse().map_err(|_| bad())?);
    if a == 0 || b == 0 {
        return Err(bad());
    }
    Ok((a, b))
}

fn seams_json(s: &SeamStats) -> serde_json::Value {
    json!({
        "seam_mean": s.seam_mean, "seam_max": s.seam_max, "inner_mean": s.inner_mean, "inner_max": s.inner_max,
        "mean_ratio": s.mean_ratio(), "max_ratio": s.max_ratio(), "seamless_1_5": s.seamless(1.5),
    })
}

/// Seam statistics of the plane at every mip level of the map's chain with at least 2 texels a
/// tile (docs/design.md, "Mip chains"): the same `tiles` of the plane, box-reduced.
fn level_seams(
    map: &[f32],
    t: &TilingSpec,
    mapping: &wangnoise::tiling::TileMapping,
    (tw, th): (u32, u32),
) -> Result<serde_json::Value, CliError> {
    let chain = MipChain::new(map.to_vec(), 1, t, None)?;
    let sampler = ChainSampler::new(&chain, mapping)?;
    let mut out = Vec::new();
    for l in 0..chain.level_count() {
        let tl = chain.tile(l);
        let (w, h) = (tw as usize * tl, th as usize * tl);
        if tl < 2 || tl >= w.min(h) {
            continue;
        }
        let plane = sampler.region(l, 0, 0, w, h);
        let st = seam_stats(ImageRef::new(&plane, w, h)?, tl, 0, 0)?;
        out.push(json!({"level": l, "tile_size": tl, "size": [w, h], "seams": seams_json(&st)}));
    }
    Ok(json!(out))
}

pub fn run(a: &AnalyzeArgs) -> Result<(), CliError> {
    // Everything is checked before the first file is written.
    let window = match a.window {
        WindowArg::None => Window::None,
        WindowArg::Hann => Window::Hann,
    };
    if a.bins == 0 || a.bins > 1 << 20 {
        return Err(CliError(format!("invalid --bins {}: accepted: 1 to {}", a.bins, 1 << 20)));
    }
    if a.zoom == 0 {
        return Err(CliError("invalid --zoom 0: accepted: a magnification of at least 1".into()));
    }
    if !(a.decades.is_finite() && a.decades > 0.0 && a.decades <= 300.0) {
        return Err(CliError(format!("invalid --decades {}: accepted: greater than 0, at most 300", a.decades)));
    }
    if let Some(f) = a.feature.filter(|f| !(f.is_finite() && *f >= 1.0)) {
        return Err(CliError(format!("invalid --feature {f}: accepted: a finite length of at least 1 pixel")));
    }
    let range = parse_range(&a.range)?;
    let input_is_map = is_map(&a.input);
    if input_is_map {
        refuse_given(&["tile_size"], "with a map: its sidecar gives the tile size")?;
    } else {
        refuse_given(&[&["plane_tiles"], MAPPING_FLAGS].concat(), "without a map's sidecar (no plane is laid)")?;
    }
    let png_plain = |p: &Path| !is_map(p) && matches!(Format::from_path(p), Ok(Format::Png8 | Format::Png16));
    if given("range") && !png_plain(&a.input) && !a.against.as_deref().is_some_and(png_plain) {
        return Err(CliError(
            "--range has no effect here: it gives the values of a PNG without a sidecar (maps, EXR and NPY carry their own); leave it out".into(),
        ));
    }
    let plane_tiles = parse_tiles(&a.plane_tiles)?;

    let limit = a.limit.bytes();
    let input = load(&a.input, range, limit)?;
    let other = a.against.as_ref().map(|p| load(p, range, limit)).transpose()?;
    check_values(&input.data, &a.input)?;
    if let (Some(o), Some(p)) = (&other, &a.against) {
        check_values(&o.data, p)?;
    }
    if let Some(o) = &other {
        if (o.width, o.height) != (input.width, input.height) {
            return Err(CliError(format!(
                "--against {} is {}x{}, but {} is {}x{}: comparisons need equal sizes",
                a.against.as_ref().map(|p| p.display().to_string()).unwrap_or_default(),
                o.width,
                o.height,
                a.input.display(),
                input.width,
                input.height
            )));
        }
    }
    let (w, h) = (input.width, input.height);
    // The surface for seams and repetition: a plane laid from a map, or the image itself.
    let (sw, sh, mapping) = match &input.sidecar {
        Some(s) => {
            let (tw, th) = plane_tiles;
            let built = a.mapping.build(s.colors, s.seed)?;
            (tw as usize * s.tile_size as usize, th as usize * s.tile_size as usize, Some(built))
        }
        None => (w, h, None),
    };
    let feature = a.feature.unwrap_or_else(|| input.sidecar.as_ref().map_or(32.0, |s| 2.0 * s.cell_size as f64));
    let params = RepetitionParams::half_window(sw, sh, feature);
    if feature > (params.max_dx as f64).hypot(params.max_dy as f64) {
        return Err(CliError(format!(
            "the feature size {feature} px (--feature) is longer than every offset of the repetition window ({}x{} px, half the {sw}x{sh} surface): give a smaller --feature or a larger surface",
            params.max_dx, params.max_dy
        )));
    }
    let file_len = |p: &Path| std::fs::metadata(p).map(|m| m.len()).unwrap_or(0);
    let read = file_len(&a.input) + a.against.as_deref().map_or(0, file_len);
    let images = if other.is_some() { 2 } else { 1 };
    let bytes = estimate_bytes(read, w, h, images, sw, sh);
    if bytes > limit {
        let what = format!("analysing a {w}x{h} image and a {sw}x{sh} surface");
        return Err(wangnoise::Error::TooLarge { what, bytes, limit }.into());
    }
    // Seam statistics need tiles smaller than the surface, so that both kinds of pair exist.
    let seam_tile = input.sidecar.as_ref().map(|s| s.tile_size as usize).or(a.tile_size.map(|t| t as usize));
    if let Some(t) = seam_tile.filter(|&t| t < 2 || t >= sw.min(sh)) {
        let flag = if input.sidecar.is_some() { "--plane-tiles: at least 2x2 tiles" } else { "--tile-size" };
        return Err(CliError(format!(
            "tile size {t} for the seam statistics of the {sw}x{sh} surface: accepted: 2 to {} ({flag})",
            sw.min(sh).saturating_sub(1)
        )));
    }

    // Written into a fresh folder beside the output, moved into place when complete.
    let staging = wangnoise_io::StagedDir::new(&a.output)?;
    let dir = staging.dir();
    let mut report = serde_json::Map::new();
    report.insert("input".into(), json!(a.input.display().to_string()));
    report.insert("size".into(), json!([w, h]));
    report.insert("window".into(), json!(window));

    let p = Periodogram::new(ImageRef::new(&input.data, w, h)?, window);
    let (pic, zoomed) = periodogram_pictures(&p, a.decades, a.zoom);
    let mut files =
        vec![write_png(dir, "periodogram.png", w, h, &pic)?, write_png(dir, "periodogram-zoom.png", w, h, &zoomed)?];
    let radial = p.radial();
    report.insert("spectrum_peak_cycles_per_pixel".into(), json!(radial.peak_freq()));
    report.insert("variance".into(), json!(p.total() / (w * h) as f64));

    let (hist, other_hist) = match &other {
        Some(o) => {
            let (x, y) = Histogram::pair(&input.data, &o.data, a.bins)?;
            (x, Some(y))
        }
        None => {
            let (lo, hi) = wangnoise::analysis::common_range(&[&input.data]);
            (Histogram::new(&input.data, a.bins, lo, hi)?, None)
        }
    };

    if let (Some(o), Some(oh)) = (&other, &other_hist) {
        let q = Periodogram::new(ImageRef::new(&o.data, w, h)?, window);
        let (qpic, _) = periodogram_pictures(&q, a.decades, a.zoom);
        files.push(write_png(dir, "periodogram-against.png", w, h, &qpic)?);
        let d = p.difference(&q)?;
        files.push(write_png(dir, "periodogram-diff.png", w, h, &difference_picture(&d))?);
        let rq = q.radial();
        files.push(write_text(
            dir,
            "radial.svg",
            &radial_svg("radial spectra", &[("input", &radial), ("against", &rq)]),
        )?);
        files.push(write_text(
            dir,
            "histogram.svg",
            &histogram_svg("histograms", &[("input", &hist), ("against", oh)]),
        )?);
        let mut hd = serde_json::Map::new();
        for norm in DiffNorm::ALL {
            let v = hist.difference(oh, norm)?;
            let name = format!("histogram-{}.png", norm.slug());
            files.push(write_png(dir, &name, v.len() * 4, 128, &bars_rgb(&v, 4, 128, true))?);
            hd.insert(norm.name().into(), json!(v));
        }
        report.insert(
            "against".into(),
            json!({
                "file": a.against.as_ref().map(|p| p.display().to_string()),
                "radial_relative_l2": radial.relative_l2(&rq)?,
                "radial_log_distance_db": radial.log_distance_db(&rq, 1e-10)?,
                "radial_sampling_floor_l2": rq.expected_sampling_l2(1),
                "histogram_total_variation": hist.total_variation(oh)?,
                "histogram_differences": hd,
            }),
        );
    } else {
        files.push(write_text(dir, "radial.svg", &radial_svg("radial spectrum", &[("input", &radial)]))?);
        files.push(write_text(dir, "histogram.svg", &histogram_svg("histogram", &[("input", &hist)]))?);
    }
    report.insert("radial_spectrum".into(), serde_json::to_value(&radial).expect("serialises"));
    report.insert("histogram".into(), serde_json::to_value(&hist).expect("serialises"));

    let (surface, tile) = match (&input.sidecar, &mapping) {
        (Some(s), Some((spec, mapping))) => {
            let t = s.tiling();
            let map_seams = seam_stats(ImageRef::new(&input.data, w, h)?, s.tile_size as usize, 0, 0)?;
            report.insert("map_seams".into(), seams_json(&map_seams));
            let plane = WangSampler::new(&input.data, 1, &t, mapping)?.region(0, 0, sw, sh);
            let (tw, th) = plane_tiles;
            report.insert("plane".into(), json!({"tiles": [tw, th], "mapping": spec.to_string(), "size": [sw, sh]}));
            report.insert("levels".into(), level_seams(&input.data, &t, mapping, plane_tiles)?);
            (plane, Some(s.tile_size as usize))
        }
        _ => (input.data.clone(), a.tile_size.map(|t| t as usize)),
    };
    if let Some(t) = tile {
        let st = seam_stats(ImageRef::new(&surface, sw, sh)?, t, 0, 0)?;
        report.insert("seams".into(), seams_json(&st));
    }
    let acf = autocorrelation(ImageRef::new(&surface, sw, sh)?, params.max_dx, params.max_dy)?;
    let rep = repetition_in(&acf, sw, sh, params).map_err(|e| {
        CliError(format!(
            "{e} (the surface's correlation is undefined at every offset of at least --feature {feature} px)"
        ))
    })?;
    files.push(write_png(dir, "autocorrelation.png", acf.width(), acf.height(), &signed_rgb(&acf.r, 1.0))?);
    report.insert("repetition".into(), serde_json::to_value(rep).expect("serialises"));
    report.insert("files".into(), json!(files));
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(report.clone())).expect("json") + "\n";
    write_text(dir, "report.json", &text)?;
    staging.finish()?;
    let dir = &a.output;

    say!("{} ({w}x{h})", a.input.display())?;
    if let Some(v) = report.get("against") {
        say!(
            "  against {}: radial spectra relative L2 {:.4} (sampling floor {:.4}), log distance {:.2} dB; histogram TV {:.4}",
            v["file"].as_str().unwrap_or(""),
            v["radial_relative_l2"].as_f64().unwrap_or(0.0),
            v["radial_sampling_floor_l2"].as_f64().unwrap_or(0.0),
            v["radial_log_distance_db"].as_f64().unwrap_or(0.0),
            v["histogram_total_variation"].as_f64().unwrap_or(0.0)
        )?;
    }
    if let Some(s) = report.get("seams") {
        say!(
            "  seams: mean jump across / inside tiles {:.3}, max {:.3}",
            s["mean_ratio"].as_f64().unwrap_or(0.0),
            s["max_ratio"].as_f64().unwrap_or(0.0)
        )?;
    }
    if let Some(levels) = report.get("levels").and_then(|v| v.as_array()) {
        let parts: Vec<String> = levels
            .iter()
            .map(|l| {
                format!(
                    "{} {:.2}/{:.2}",
                    l["level"],
                    l["seams"]["mean_ratio"].as_f64().unwrap_or(0.0),
                    l["seams"]["max_ratio"].as_f64().unwrap_or(0.0)
                )
            })
            .collect();
        say!("  seams at each mip level (level mean/max): {}", parts.join(", "))?;
    }
    say!(
        "  repetition index {:.4} at offset ({}, {}) of a {sw}x{sh} surface (offsets >= {feature} px, |dx| <= {}, |dy| <= {})",
        rep.index, rep.offset.0, rep.offset.1, params.max_dx, params.max_dy
    )?;
    say!("wrote {} files and report.json to {}", files.len(), dir.display())?;
    Ok(())
}
