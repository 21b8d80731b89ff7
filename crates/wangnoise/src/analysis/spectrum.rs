//! Periodograms (the squared magnitude of the Fourier transform, the paper's §7.1 estimate of
//! the power spectrum), their radial averages, and distances between them.

use super::fft::fft2;
use super::ImageRef;
use crate::error::{Error, Result};
use rustfft::num_complex::Complex64;

/// Taper applied before the transform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Window {
    /// None: the image as it is, read as one period of a torus. A Wang map *is* seamless on
    /// its torus; an unbounded crop is not, and its periodogram gains a cross along the axes.
    #[default]
    None,
    /// Separable Hann taper `sin^2(pi (x + 0.5) / w)`, which removes that cross from both.
    Hann,
}

/// `P(kx, ky) = |F(kx, ky)|^2 / (w h)` of the image with its mean removed (so `P(0, 0) = 0`),
/// stored with DC at index 0 (FFT order). Parseval: the sum of `P` is the sum of squared
/// deviations from the mean. With a Hann window the division is by `sum window^2` instead of
/// `w h`, so the expected total stays the same.
#[derive(Debug, Clone, PartialEq)]
pub struct Periodogram {
    /// Columns of the image (and of the periodogram).
    pub width: usize,
    /// Rows of the image.
    pub height: usize,
    /// The taper applied before the transform.
    pub window: Window,
    /// `width * height` values, row `ky`, column `kx`, FFT order.
    pub power: Vec<f64>,
}

fn hann(n: usize) -> Vec<f64> {
    (0..n).map(|i| (std::f64::consts::PI * (i as f64 + 0.5) / n as f64).sin().powi(2)).collect()
}

impl Periodogram {
    /// The periodogram of `img` with `window` applied.
    pub fn new(img: ImageRef<'_>, window: Window) -> Periodogram {
        let (w, h) = (img.width(), img.height());
        let mean = img.mean();
        let (wx, wy) = match window {
            Window::None => (vec![1.0; w], vec![1.0; h]),
            Window::Hann => (hann(w), hann(h)),
        };
        let mut buf: Vec<Complex64> = img
            .data()
            .iter()
            .enumerate()
            .map(|(i, &v)| Complex64::new((v as f64 - mean) * wx[i % w] * wy[i / w], 0.0))
            .collect();
        fft2(&mut buf, w, h, false);
        let norm = wx.iter().map(|v| v * v).sum::<f64>() * wy.iter().map(|v| v * v).sum::<f64>();
        let power = buf.iter().map(|c| c.norm_sqr() / norm).collect();
        Periodogram { width: w, height: h, window, power }
    }

    /// Signed frequency index of FFT index `k` of an `n`-point transform.
    #[inline]
    fn signed(k: usize, n: usize) -> i64 {
        if k <= n / 2 {
            k as i64
        } else {
            k as i64 - n as i64
        }
    }

    /// The values re-ordered so that DC sits at `(width / 2, height / 2)` (as the paper's
    /// Table 1 shows them).
    pub fn centred(&self) -> Vec<f64> {
        let (w, h) = (self.width, self.height);
        let mut out = vec![0.0; w * h];
        for ky in 0..h {
            let y = (ky + h / 2) % h;
            for kx in 0..w {
                out[y * w + (kx + w / 2) % w] = self.power[ky * w + kx];
            }
        }
        out
    }

    /// The sum of the power: the image's (windowed) sum of squared deviations from its mean.
    pub fn total(&self) -> f64 {
        self.power.iter().sum()
    }

    /// Average power in rings of the frequency radius `sqrt(fx^2 + fy^2)` (cycles per pixel):
    /// ring `b` holds the frequencies whose radius rounds to `b / min(w, h)`, for `b` from 0
    /// (DC alone) up to `min(w, h) / 2` (Nyquist); frequencies beyond lie in the corners and are
    /// left out.
    pub fn radial(&self) -> RadialSpectrum {
        let (w, h) = (self.width, self.height);
        let n = w.min(h) as f64;
        let bins = w.min(h) / 2 + 1;
        let mut sum = vec![0.0f64; bins];
        let mut count = vec![0u64; bins];
        for ky in 0..h {
            let fy = Self::signed(ky, h) as f64 / h as f64;
            for kx in 0..w {
                let fx = Self::signed(kx, w) as f64 / w as f64;
                let b = ((fx * fx + fy * fy).sqrt() * n).round() as usize;
                if b < bins {
                    sum[b] += self.power[ky * w + kx];
                    count[b] += 1;
                }
            }
        }
        let power = sum.iter().zip(&count).map(|(s, &c)| if c > 0 { s / c as f64 } else { 0.0 }).collect();
        let freq = (0..bins).map(|b| b as f64 / n).collect();
        RadialSpectrum { freq, power, count }
    }

    /// `self - other`, centred like [`centred`](Self::centred): the paper's linear difference.
    pub fn difference(&self, other: &Periodogram) -> Result<Vec<f64>> {
        if (self.width, self.height) != (other.width, other.height) {
            return Err(Error::invalid(
                "periodogram size",
                format!("{}x{}", other.width, other.height),
                format!("a difference needs equal sizes ({}x{} here)", self.width, self.height),
            ));
        }
        Ok(self.centred().iter().zip(other.centred()).map(|(a, b)| a - b).collect())
    }
}

/// A radially averaged power spectrum.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RadialSpectrum {
    /// Ring centres in cycles per pixel.
    pub freq: Vec<f64>,
    /// Mean periodogram value of each ring.
    pub power: Vec<f64>,
    /// Frequencies in each ring.
    pub count: Vec<u64>,
}

fn same_rings(a: &RadialSpectrum, b: &RadialSpectrum) -> Result<()> {
    if a.freq != b.freq {
        return Err(Error::invalid(
            "radial spectrum",
            format!("{} rings", b.freq.len()),
            format!("comparisons need the same rings ({} here): images of equal size", a.freq.len()),
        ));
    }
    Ok(())
}

impl RadialSpectrum {
    /// Relative L2 difference `||a - b|| / ||b||` over every ring but DC, with `self = a` and
    /// `reference = b`. Linear power, so it weighs the rings where the noise has its energy.
    pub fn relative_l2(&self, reference: &RadialSpectrum) -> Result<f64> {
        same_rings(self, reference)?;
        let (mut d, mut r) = (0.0, 0.0);
        for (a, b) in self.power.iter().zip(&reference.power).skip(1) {
            d += (a - b) * (a - b);
            r += b * b;
        }
        Ok(if r > 0.0 { (d / r).sqrt() } else { 0.0 })
    }

    /// Root mean square of `10 log10(a / b)` in decibels over the rings but DC where both are
    /// at least `floor` times the larger peak: the shape of the spectrum on a log scale, which
    /// the relative L2 difference does not see where the power is small.
    pub fn log_distance_db(&self, reference: &RadialSpectrum, floor: f64) -> Result<f64> {
        same_rings(self, reference)?;
        let peak = self.power.iter().chain(&reference.power).skip(1).cloned().fold(0.0, f64::max);
        let (mut s, mut n) = (0.0, 0u64);
        for (a, b) in self.power.iter().zip(&reference.power).skip(1) {
            if *a > floor * peak && *b > floor * peak {
                let db = 10.0 * (a / b).log10();
                s += db * db;
                n += 1;
            }
        }
        Ok(if n > 0 { (s / n as f64).sqrt() } else { 0.0 })
    }

    /// Expected relative L2 difference between two *independent* estimates of the same
    /// spectrum, each the mean of `n` periodograms of this size (the Gaussian sampling floor of
    /// [`relative_l2`](Self::relative_l2)). A periodogram value is the true power times an
    /// exponential variable of mean 1 (chi-square with 2 degrees of freedom, over 2); a real
    /// image's periodogram is symmetric, so ring `b` averages about `count_b / 2` independent
    /// values and has relative variance `2 / count_b`, or `2 / (n count_b)` for a mean of `n`.
    /// The difference of two such estimates has variance `4 / (n count_b) S_b^2`; summed over
    /// the rings and divided by `sum S_b^2` (this spectrum standing in for `S`). Noises that are
    /// not Gaussian fluctuate more (see `docs/analysis.md`), so this is a floor, not a bound.
    pub fn expected_sampling_l2(&self, n: u32) -> f64 {
        let n = n.max(1) as f64;
        let (mut d, mut r) = (0.0, 0.0);
        for (s, &c) in self.power.iter().zip(&self.count).skip(1) {
            if c > 0 {
                d += 4.0 / (n * c as f64) * s * s;
                r += s * s;
            }
        }
        if r > 0.0 {
            (d / r).sqrt()
        } else {
            0.0
        }
    }

    /// The ring-by-ring mean of spectra of images of one size (the estimate from several
    /// independent images).
    pub fn mean(spectra: &[RadialSpectrum]) -> Result<RadialSpectrum> {
        let first = spectra.first().ok_or_else(|| Error::invalid("radial spectra", 0, "accepted: at least one"))?;
        let mut out = first.clone();
        for s in &spectra[1..] {
            same_rings(first, s)?;
            for (o, p) in out.power.iter_mut().zip(&s.power) {
                *o += p;
            }
        }
        let n = spectra.len() as f64;
        out.power.iter_mut().for_each(|p| *p /= n);
        Ok(out)
    }

    /// The ring with the most power (not DC): the frequency of the noise's features.
    pub fn peak_freq(&self) -> f64 {
        let mut best = (0usize, f64::MIN);
        for (i, &p) in self.power.iter().enumerate().skip(1) {
            if p > best.1 {
                best = (i, p);
            }
        }
        self.freq.get(best.0).copied().unwrap_or(0.0)
    }
}
