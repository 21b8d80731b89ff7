//! `wangnoise analyze`: periodogram, radial spectrum, histogram, seam statistics and the
//! repetition index of a map or a plane, and the differences against a second image (the
//! paper's §7.1, Tables 1 and 2). Definitions: `docs/analysis.md`.

use crate::args::MappingArgs;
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
use wangnoise::raster::WangSampler;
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

/// Read a map (with its sidecar) or a plain image; 3 channels become luma.
pub fn load(path: &Path, range: ValueRange) -> Result<Loaded, CliError> {
    let is_json = path.extension().and_then(|e| e.to_str()).is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let (img, sidecar) = if is_json || wangnoise_io::sidecar_path_for(path).is_file() {
        let m = wangnoise_io::read_map(path)?;
        (m.image, Some(m.sidecar))
    } else {
        let format = Format::from_path(path)?;
        let img = match wangnoise_io::read_image(path, format, range) {
            // A .png may hold 8-bit samples.
            Err(_) if format == Format::Png16 => wangnoise_io::read_image(path, Format::Png8, range)?,
            r => r?,
        };
        (img, None)
    };
    let data = if img.channels == 3 { luma(&img.data) } else { img.data };
    Ok(Loaded { data, width: img.width, height: img.height, sidecar })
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
            colour: plot::COLOURS[i % plot::COLOURS.len()],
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
            colour: plot::COLOURS[i % plot::COLOURS.len()],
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

pub fn run(a: &AnalyzeArgs) -> Result<(), CliError> {
    let range = parse_range(&a.range)?;
    let window = match a.window {
        WindowArg::None => Window::None,
        WindowArg::Hann => Window::Hann,
    };
    if a.bins == 0 {
        return Err(CliError("invalid --bins 0: at least 1".into()));
    }
    let input = load(&a.input, range)?;
    let other = a.against.as_ref().map(|p| load(p, range)).transpose()?;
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
    let dir = &a.output;
    std::fs::create_dir_all(dir).map_err(|e| CliError(format!("cannot create {}: {e}", dir.display())))?;
    let (w, h) = (input.width, input.height);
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

    // The surface for seams and repetition: a plane laid from a map, or the image itself.
    let (surface, sw, sh, tile, feature) = match &input.sidecar {
        Some(s) => {
            let t = TilingSpec { colours: s.colors, tile_size: s.tile_size, band: Some(s.band) };
            let map_seams = seam_stats(ImageRef::new(&input.data, w, h)?, s.tile_size as usize, 0, 0)?;
            report.insert("map_seams".into(), seams_json(&map_seams));
            let (tw, th) = parse_tiles(&a.plane_tiles)?;
            let (spec, mapping) = a.mapping.build(s.colors, s.seed)?;
            let (pw, ph) = (tw as usize * s.tile_size as usize, th as usize * s.tile_size as usize);
            wangnoise::raster::check_memory("a plane to analyse", pw as u64, ph as u64, 6, 4 << 30)?;
            let plane = WangSampler::new(&input.data, 1, &t, &mapping)?.region(0, 0, pw, ph);
            report.insert("plane".into(), json!({"tiles": [tw, th], "mapping": spec.to_string(), "size": [pw, ph]}));
            (plane, pw, ph, Some(s.tile_size as usize), a.feature.unwrap_or(2.0 * s.cell_size as f64))
        }
        None => (input.data.clone(), w, h, a.tile_size.map(|t| t as usize), a.feature.unwrap_or(32.0)),
    };
    if let Some(t) = tile {
        let st = seam_stats(ImageRef::new(&surface, sw, sh)?, t, 0, 0)?;
        report.insert("seams".into(), seams_json(&st));
    }
    let params = RepetitionParams::half_window(sw, sh, feature);
    let acf = autocorrelation(ImageRef::new(&surface, sw, sh)?, params.max_dx, params.max_dy)?;
    let rep = repetition_in(&acf, sw, sh, params)?;
    files.push(write_png(dir, "autocorrelation.png", acf.width(), acf.height(), &signed_rgb(&acf.r, 1.0))?);
    report.insert("repetition".into(), serde_json::to_value(rep).expect("serialises"));
    report.insert("files".into(), json!(files));
    let text = serde_json::to_string_pretty(&serde_json::Value::Object(report.clone())).expect("json") + "\n";
    write_text(dir, "report.json", &text)?;

    println!("{} ({w}x{h})", a.input.display());
    if let Some(v) = report.get("against") {
        println!(
            "  against {}: radial spectra relative L2 {:.4} (sampling floor {:.4}), log distance {:.2} dB; histogram TV {:.4}",
            v["file"].as_str().unwrap_or(""),
            v["radial_relative_l2"].as_f64().unwrap_or(0.0),
            v["radial_sampling_floor_l2"].as_f64().unwrap_or(0.0),
            v["radial_log_distance_db"].as_f64().unwrap_or(0.0),
            v["histogram_total_variation"].as_f64().unwrap_or(0.0)
        );
    }
    if let Some(s) = report.get("seams") {
        println!(
            "  seams: mean jump across / inside tiles {:.3}, max {:.3}",
            s["mean_ratio"].as_f64().unwrap_or(0.0),
            s["max_ratio"].as_f64().unwrap_or(0.0)
        );
    }
    println!(
        "  repetition index {:.4} at offset ({}, {}) of a {sw}x{sh} surface (offsets >= {feature} px, |dx| <= {}, |dy| <= {})",
        rep.index, rep.offset.0, rep.offset.1, params.max_dx, params.max_dy
    );
    println!("wrote {} files and report.json to {}", files.len(), dir.display());
    Ok(())
}
