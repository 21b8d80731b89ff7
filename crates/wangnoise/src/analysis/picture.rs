//! Pictures of analysis results as 8-bit RGB buffers (no I/O): log-scaled periodograms, signed
//! differences colored orange (positive) and blue (negative) as in the paper's Tables 1 and 2,
//! and bar charts of histograms.

/// Orange of positive differences.
pub const ORANGE: [u8; 3] = [255, 140, 0];
/// Blue of negative differences.
pub const BLUE: [u8; 3] = [30, 130, 255];

/// Values shown on a log scale: `log10(v / peak)` mapped from `-decades` (black) to 0 (white).
pub fn log_scaled(values: &[f64], decades: f64) -> Vec<f32> {
    let peak = values.iter().cloned().fold(0.0, f64::max);
    if peak <= 0.0 {
        return vec![0.0; values.len()];
    }
    values.iter().map(|&v| ((v / peak).max(1e-300).log10() / decades + 1.0).clamp(0.0, 1.0) as f32).collect()
}

/// Grey RGB of values in `[0, 1]`.
pub fn grey(values: &[f32]) -> Vec<u8> {
    values.iter().flat_map(|&v| [(v.clamp(0.0, 1.0) * 255.0).round() as u8; 3]).collect()
}

/// A signed value as a color on black: `|v| / scale` (clamped to 1, then gamma 1/2 so small
/// differences stay visible) of orange where `v > 0`, of blue where `v < 0`.
pub fn signed_color(v: f64, scale: f64) -> [u8; 3] {
    let t = if scale > 0.0 { (v.abs() / scale).min(1.0).sqrt() } else { 0.0 };
    let c = if v >= 0.0 { ORANGE } else { BLUE };
    c.map(|x| (x as f64 * t).round() as u8)
}

/// Signed values as an RGB image (see [`signed_color`]).
pub fn signed_rgb(values: &[f64], scale: f64) -> Vec<u8> {
    values.iter().flat_map(|&v| signed_color(v, scale)).collect()
}

/// The `q`-quantile (0..=1) of `|values|`, a robust scale for [`signed_rgb`] ("difference
/// enhanced for better visibility": everything above it saturates).
pub fn abs_quantile(values: &[f64], q: f64) -> f64 {
    let mut a: Vec<f64> = values.iter().map(|v| v.abs()).filter(|v| v.is_finite()).collect();
    if a.is_empty() {
        return 0.0;
    }
    let i = ((a.len() - 1) as f64 * q.clamp(0.0, 1.0)).round() as usize;
    let (_, v, _) = a.select_nth_unstable_by(i, |x, y| x.total_cmp(y));
    *v
}

/// The centre `1/factor` of a `w x h` image magnified `factor` times (nearest), same size:
/// the paper's "zoomed in part" of a periodogram.
pub fn zoom_centre<T: Copy>(values: &[T], w: usize, h: usize, factor: usize) -> Vec<T> {
    let f = factor.max(1);
    let (cw, ch) = (w / f, h / f);
    let (x0, y0) = ((w - cw) / 2, (h - ch) / 2);
    let mut out = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            out.push(values[(y0 + (y / f).min(ch.saturating_sub(1))) * w + x0 + (x / f).min(cw.saturating_sub(1))]);
        }
    }
    out
}

/// A bar chart `bins * bar_w` pixels wide and `height` high of values in `[-1, 1]` around a
/// middle baseline (signed: orange up, blue down) or of values in `[0, 1]` from the bottom
/// (unsigned: dark grey), on white.
pub fn bars_rgb(values: &[f64], bar_w: usize, height: usize, signed: bool) -> Vec<u8> {
    let w = values.len() * bar_w;
    let mut rgb = vec![255u8; w * height * 3];
    let base = if signed { height / 2 } else { height };
    for (i, &v) in values.iter().enumerate() {
        let v = if v.is_finite() { v.clamp(-1.0, 1.0) } else { 0.0 };
        let (color, range) = if signed {
            let len = (v.abs() * (height / 2) as f64).round() as usize;
            if v >= 0.0 {
                (ORANGE, base - len.min(base)..base)
            } else {
                (BLUE, base..(base + len).min(height))
            }
        } else {
            let len = (v.max(0.0) * height as f64).round() as usize;
            ([60, 60, 60], height - len.min(height)..height)
        };
        for y in range {
            for x in i * bar_w..(i + 1) * bar_w {
                let p = (y * w + x) * 3;
                rgb[p..p + 3].copy_from_slice(&color);
            }
        }
    }
    if signed {
        for x in 0..w {
            let p = (base.min(height - 1) * w + x) * 3;
            rgb[p..p + 3].copy_from_slice(&[150, 150, 150]);
        }
    }
    rgb
}
