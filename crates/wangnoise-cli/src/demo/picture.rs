//! How the demo turns values into pictures: each picture over its own range (stated in its
//! caption), crops, and montages of pictures side by side.

use crate::CliError;
use wangnoise::field::{NoiseKind, NoiseSpec};
use wangnoise_io::ValueRange;

/// The value range a picture is drawn over (black to white), and how it was chosen.
pub struct Shown {
    pub range: ValueRange,
    /// True when the range is the picture's own min and max.
    measured: bool,
}

impl Shown {
    /// The picture's own min and max (full contrast), except for Gabor noise, whose rare
    /// extremes (beyond 4 sigma) would grey the picture out: it is drawn over its nominal
    /// +-3 sigma and values beyond clip.
    pub fn of(spec: &NoiseSpec, data: &[f32]) -> Result<Shown, CliError> {
        Ok(match spec.noise {
            NoiseKind::Gabor { .. } | NoiseKind::GaborIsotropic { .. } => {
                let (lo, hi) = spec.noise.nominal_range();
                Shown { range: ValueRange::new(lo as f64, hi as f64)?, measured: false }
            }
            _ => Shown::measured(data)?,
        })
    }

    /// The data's own min and max.
    pub fn measured(data: &[f32]) -> Result<Shown, CliError> {
        Ok(Shown { range: ValueRange::measure(data)?, measured: true })
    }

    /// The caption's note on the grey scale, e.g. "grey: black -0.712 to white 0.684 (this
    /// image's min and max)".
    pub fn note(&self) -> String {
        let why = if self.measured { "this image's min and max" } else { "nominal +-3 sigma, values beyond clip" };
        format!("grey: black {:.3} to white {:.3} ({why})", self.range.min(), self.range.max())
    }

    /// 8-bit grey levels of `data` over the range.
    pub fn grey8(&self, data: &[f32]) -> Vec<u8> {
        data.iter().map(|&v| (self.range.to_unit(v) * 255.0).round() as u8).collect()
    }
}

/// The `cw x ch` block at `(x0, y0)` of a picture `w` pixels wide with `channels` bytes a pixel.
pub fn crop(px: &[u8], w: usize, channels: usize, (x0, y0): (usize, usize), (cw, ch): (usize, usize)) -> Vec<u8> {
    (y0..y0 + ch).flat_map(|y| &px[(y * w + x0) * channels..(y * w + x0 + cw) * channels]).copied().collect()
}

/// Pictures of one height (each `(bytes, width)`) side by side, `gap` white pixels apart.
/// Returns the montage and its width.
pub fn side_by_side(parts: &[(&[u8], usize)], height: usize, channels: usize, gap: usize) -> (Vec<u8>, usize) {
    let width = parts.iter().map(|p| p.1).sum::<usize>() + gap * parts.len().saturating_sub(1);
    let mut out = vec![255u8; width * height * channels];
    let mut x0 = 0;
    for (px, w) in parts {
        for y in 0..height {
            let dst = (y * width + x0) * channels;
            out[dst..dst + w * channels].copy_from_slice(&px[y * w * channels..(y + 1) * w * channels]);
        }
        x0 += w + gap;
    }
    (out, width)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crops_and_montages_keep_pixels_in_place() {
        // A 4x3 grey picture whose value is 10 y + x.
        let px: Vec<u8> = (0..3).flat_map(|y| (0..4).map(move |x| 10 * y + x)).collect();
        assert_eq!(crop(&px, 4, 1, (1, 1), (2, 2)), vec![11, 12, 21, 22]);
        let a = crop(&px, 4, 1, (0, 0), (1, 3));
        let b = crop(&px, 4, 1, (3, 0), (1, 3));
        let (m, w) = side_by_side(&[(&a, 1), (&b, 1)], 3, 1, 2);
        assert_eq!(w, 4);
        assert_eq!(m, vec![0, 255, 255, 3, 10, 255, 255, 13, 20, 255, 255, 23]);
    }

    #[test]
    fn measured_pictures_span_black_to_white() {
        let data = [0.55f32, 0.6, 0.8, 0.7];
        let s = Shown::measured(&data).unwrap();
        assert_eq!(s.grey8(&data), vec![0, 51, 255, 153]);
        assert!(s.note().contains("0.550") && s.note().contains("0.800"), "{}", s.note());
    }
}
