//! The repetition index of a rendered surface: how strongly the surface resembles a shifted
//! copy of itself, at the worst shift beyond the feature size. Defined in `docs/analysis.md`.
//!
//! For an image `f` of `w x h` pixels and an offset `d = (dx, dy)`, `r(d)` is the Pearson
//! correlation between `f(p)` and `f(p + d)` over every pixel `p` for which both lie in the
//! image (the *overlap* of the image and its shifted copy, `(w - |dx|) (h - |dy|)` pixels).
//! Within a window `|dx| <= Wx`, `|dy| <= Wy` and outside the disc `|d| < rho` (the feature
//! size: nearby pixels of any smooth noise are correlated), the index is the largest `r(d)`,
//! reported with the offset where it occurs. Plain periodic tiling of period `P < w` scores
//! exactly 1 at `(P, 0)`; white noise scores about `4.5 / sqrt(overlap)`.
//!
//! `r(d)` comes from the linear (zero-padded, not circular) autocorrelation by FFT, and the
//! per-overlap means and variances from summed-area tables (in `f64`), so the whole window
//! costs two FFTs of `(w + Wx) x (h + Wy)` points. The FFTs run in `f32`: the correlation sums
//! then carry a relative error of about `1e-6` of the image's energy, a few `1e-6` in `r`.

use super::fft::{fft2, smooth_size};
use super::ImageRef;
use crate::error::{Error, Result};
use rayon::prelude::*;
use rustfft::num_complex::Complex32;

/// Where the index looks.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RepetitionParams {
    /// Offsets shorter than this many pixels are left out (the feature size).
    pub min_offset: f64,
    /// Largest `|dx|` searched.
    pub max_dx: usize,
    /// Largest `|dy|` searched.
    pub max_dy: usize,
}

impl RepetitionParams {
    /// The standard window: half the image each way (so every overlap holds at least a quarter
    /// of the image), offsets of at least `min_offset` pixels.
    pub fn half_window(width: usize, height: usize, min_offset: f64) -> Self {
        RepetitionParams { min_offset, max_dx: width / 2, max_dy: height / 2 }
    }
}

/// The repetition index and where it occurs.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Repetition {
    /// `max r(d)` over the window.
    pub index: f64,
    /// The offset `(dx, dy)` of the maximum, with `dy > 0`, or `dy = 0` and `dx > 0`
    /// (`r(d) = r(-d)`); of several within 1e-5 of it (the FFT's rounding), the shortest.
    pub offset: (i64, i64),
    /// Pixels in the overlap at that offset.
    pub overlap: u64,
    /// The window searched.
    pub params: RepetitionParams,
}

/// `r(d)` over the window: `(2 max_dx + 1) x (2 max_dy + 1)` values, `(0, 0)` in the middle;
/// NaN where the overlap has no variance.
#[derive(Debug, Clone, PartialEq)]
pub struct Autocorrelation {
    /// Largest `|dx|` held.
    pub max_dx: usize,
    /// Largest `|dy|` held.
    pub max_dy: usize,
    /// The values, row `dy + max_dy`, column `dx + max_dx` (see [`Autocorrelation::at`]).
    pub r: Vec<f64>,
}

impl Autocorrelation {
    /// Columns of the window: `2 max_dx + 1`.
    pub fn width(&self) -> usize {
        2 * self.max_dx + 1
    }
    /// Rows of the window: `2 max_dy + 1`.
    pub fn height(&self) -> usize {
        2 * self.max_dy + 1
    }
    /// `r(dx, dy)`.
    pub fn at(&self, dx: i64, dy: i64) -> f64 {
        let x = (dx + self.max_dx as i64) as usize;
        let y = (dy + self.max_dy as i64) as usize;
        self.r[y * self.width() + x]
    }
}

/// Summed-area table with a zero first row and column: `s[y][x]` = sum over `[0, x) x [0, y)`.
struct Integral {
    w1: usize,
    s: Vec<f64>,
}

impl Integral {
    fn new(w: usize, h: usize, f: impl Fn(usize) -> f64) -> Self {
        let w1 = w + 1;
        let mut s = vec![0.0; w1 * (h + 1)];
        for y in 0..h {
            let mut run = 0.0;
            for x in 0..w {
                run += f(y * w + x);
                s[(y + 1) * w1 + x + 1] = s[y * w1 + x + 1] + run;
            }
        }
        Integral { w1, s }
    }
    /// Sum over `[x0, x1) x [y0, y1)`.
    #[inline]
    fn rect(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> f64 {
        let w = self.w1;
        self.s[y1 * w + x1] - self.s[y0 * w + x1] - self.s[y1 * w + x0] + self.s[y0 * w + x0]
    }
}

/// Normalised autocorrelation `r(d)` for every `|dx| <= max_dx`, `|dy| <= max_dy`.
pub fn autocorrelation(img: ImageRef<'_>, max_dx: usize, max_dy: usize) -> Result<Autocorrelation> {
    Ok(autocorrelations(&[img], max_dx, max_dy)?.remove(0))
}

/// [`autocorrelation`] of several images of one size. Two real images share one complex FFT
/// (one in the real part, one in the imaginary part), so a pair costs what one does.
pub fn autocorrelations(imgs: &[ImageRef<'_>], max_dx: usize, max_dy: usize) -> Result<Vec<Autocorrelation>> {
    let Some(first) = imgs.first() else {
        return Ok(Vec::new());
    };
    let (w, h) = (first.width(), first.height());
    if let Some(o) = imgs.iter().find(|i| (i.width(), i.height()) != (w, h)) {
        return Err(Error::invalid(
            "autocorrelation image size",
            format!("{}x{}", o.width(), o.height()),
            format!("images analysed together must share one size ({w}x{h} here)"),
        ));
    }
    if max_dx >= w || max_dy >= h {
        return Err(Error::invalid(
            "autocorrelation window",
            format!("{max_dx}x{max_dy}"),
            format!("offsets must stay below the image size {w}x{h}"),
        ));
    }
    // Padding by the window keeps the circular correlation from wrapping inside it.
    let (pw, ph) = (smooth_size(w + max_dx), smooth_size(h + max_dy));
    let mut out = Vec::with_capacity(imgs.len());
    for pair in imgs.chunks(2) {
        let g: Vec<Vec<f64>> = pair
            .iter()
            .map(|img| {
                let mean = img.mean();
                img.data().iter().map(|&v| v as f64 - mean).collect()
            })
            .collect();
        let mut buf = vec![Complex32::new(0.0, 0.0); pw * ph];
        buf.par_chunks_mut(pw).take(h).enumerate().for_each(|(y, row)| {
            for x in 0..w {
                row[x].re = g[0][y * w + x] as f32;
                if let Some(b) = g.get(1) {
                    row[x].im = b[y * w + x] as f32;
                }
            }
        });
        fft2(&mut buf, pw, ph, false);
        // With z = a + i b: A(k) = (Z(k) + conj Z(-k)) / 2, B(k) = (Z(k) - conj Z(-k)) / 2i.
        // |A|^2 and |B|^2 are real and even, so the inverse of |A|^2 + i |B|^2 is
        // acf(a) + i acf(b).
        let z = buf.clone();
        buf.par_chunks_mut(pw).enumerate().for_each(|(ky, row)| {
            let my = (ph - ky) % ph;
            for (kx, c) in row.iter_mut().enumerate() {
                let zk = z[ky * pw + kx];
                let zm = z[my * pw + (pw - kx) % pw].conj();
                let a = (zk + zm) * 0.5;
                let b = (zk - zm) * 0.5;
                *c = Complex32::new(a.norm_sqr(), b.norm_sqr());
            }
        });
        drop(z);
        fft2(&mut buf, pw, ph, true);
        for (n, g) in g.iter().enumerate() {
            out.push(normalise(&buf, pw, ph, g, w, h, max_dx, max_dy, n == 1));
        }
    }
    Ok(out)
}

/// `r(d)` from the raw correlation sums in `buf` (real part, or imaginary with `imag`).
#[allow(clippy::too_many_arguments)]
fn normalise(
    buf: &[Complex32],
    pw: usize,
    ph: usize,
    g: &[f64],
    w: usize,
    h: usize,
    max_dx: usize,
    max_dy: usize,
    imag: bool,
) -> Autocorrelation {
    let scale = 1.0 / (pw * ph) as f64;
    let s1 = Integral::new(w, h, |i| g[i]);
    let s2 = Integral::new(w, h, |i| g[i] * g[i]);
    let (ww, hh) = (2 * max_dx + 1, 2 * max_dy + 1);
    let mut r = vec![f64::NAN; ww * hh];
    r.par_chunks_mut(ww).enumerate().for_each(|(yi, row)| {
        let dy = yi as i64 - max_dy as i64;
        // Overlap rows: p.y in [ya, yb), p.y + dy in [qa, qb).
        let (ya, yb) = ((-dy).max(0) as usize, (h as i64 - dy.max(0)) as usize);
        let (qa, qb) = ((ya as i64 + dy) as usize, (yb as i64 + dy) as usize);
        let ky = dy.rem_euclid(ph as i64) as usize;
        for (xi, out) in row.iter_mut().enumerate() {
            let dx = xi as i64 - max_dx as i64;
            let (xa, xb) = ((-dx).max(0) as usize, (w as i64 - dx.max(0)) as usize);
            let (pa, pb) = ((xa as i64 + dx) as usize, (xb as i64 + dx) as usize);
            let n = ((xb - xa) * (yb - ya)) as f64;
            let c = buf[ky * pw + dx.rem_euclid(pw as i64) as usize];
            let a = if imag { c.im } else { c.re } as f64 * scale;
            let (m1, m2) = (s1.rect(xa, ya, xb, yb), s1.rect(pa, qa, pb, qb));
            let (q1, q2) = (s2.rect(xa, ya, xb, yb), s2.rect(pa, qa, pb, qb));
            let (v1, v2) = (q1 - m1 * m1 / n, q2 - m2 * m2 / n);
            // A variance below 1e-12 of the sum of squares is rounding: a constant overlap.
            if v1 > 1e-12 * q1 && v2 > 1e-12 * q2 {
                *out = ((a - m1 * m2 / n) / (v1 * v2).sqrt()).clamp(-1.0, 1.0);
            }
        }
    });
    Autocorrelation { max_dx, max_dy, r }
}

/// The repetition index of `img` (see the module docs).
pub fn repetition_index(img: ImageRef<'_>, params: RepetitionParams) -> Result<Repetition> {
    Ok(repetition_indices(&[img], params)?.remove(0))
}

/// [`repetition_index`] of several images of one size, two per FFT.
pub fn repetition_indices(imgs: &[ImageRef<'_>], params: RepetitionParams) -> Result<Vec<Repetition>> {
    if !(params.min_offset.is_finite() && params.min_offset >= 1.0) {
        return Err(Error::invalid(
            "repetition min offset",
            params.min_offset,
            "accepted: at least 1 pixel (the feature size of the surface)",
        ));
    }
    let acfs = autocorrelations(imgs, params.max_dx, params.max_dy)?;
    acfs.iter().zip(imgs).map(|(acf, img)| repetition_in(acf, img.width(), img.height(), params)).collect()
}

/// The repetition index read from an autocorrelation of a `width x height` image (whose
/// window must cover `params`' window).
pub fn repetition_in(
    acf: &Autocorrelation,
    width: usize,
    height: usize,
    params: RepetitionParams,
) -> Result<Repetition> {
    if params.max_dx > acf.max_dx || params.max_dy > acf.max_dy {
        return Err(Error::invalid(
            "repetition window",
            format!("{}x{}", params.max_dx, params.max_dy),
            format!("must lie within the autocorrelation's {}x{}", acf.max_dx, acf.max_dy),
        ));
    }
    if !(params.min_offset.is_finite() && params.min_offset >= 1.0) {
        return Err(Error::invalid(
            "repetition min offset",
            params.min_offset,
            "accepted: at least 1 pixel (the feature size of the surface)",
        ));
    }
    let r2 = params.min_offset * params.min_offset;
    let mut best: Option<(f64, i64, i64)> = None;
    for dy in 0..=params.max_dy as i64 {
        let from = if dy == 0 { 1 } else { -(params.max_dx as i64) };
        for dx in from..=params.max_dx as i64 {
            if ((dx * dx + dy * dy) as f64) < r2 {
                continue;
            }
            let v = acf.at(dx, dy);
            if v.is_nan() {
                continue;
            }
            if best.map_or(true, |b| v > b.0) {
                best = Some((v, dx, dy));
            }
        }
    }
    let (index, mut dx, mut dy) = best.ok_or_else(|| {
        Error::invalid(
            "repetition window",
            format!("{}x{} beyond {} px", params.max_dx, params.max_dy, params.min_offset),
            "holds no offset with a defined correlation: widen the window or lower the feature size",
        )
    })?;
    // Report the shortest offset that reaches the maximum (to rounding): a periodic surface
    // scores 1 at every multiple of its period, and the period itself is the one to name.
    let mut len2 = dx * dx + dy * dy;
    for y in 0..=params.max_dy as i64 {
        let from = if y == 0 { 1 } else { -(params.max_dx as i64) };
        for x in from..=params.max_dx as i64 {
            let l2 = x * x + y * y;
            if l2 < len2 && (l2 as f64) >= r2 && acf.at(x, y) >= index - 1e-5 {
                (dx, dy, len2) = (x, y, l2);
            }
        }
    }
    let overlap = (width - dx.unsigned_abs() as usize) as u64 * (height - dy as usize) as u64;
    Ok(Repetition { index, offset: (dx, dy), overlap, params })
}
