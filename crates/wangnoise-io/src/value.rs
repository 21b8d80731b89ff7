//! How noise values map to stored integers: a range `[min, max]` maps linearly to `[0, 1]`,
//! which is quantised to `0..=levels` (255 for 8-bit, 65535 for 16-bit PNG).

use crate::error::{IoError, Result};

/// A closed value range `[min, max]`, finite, `min <= max`. `min == max` is allowed (a constant
/// image): every value then encodes as 0 and decodes back to `min`, exactly.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValueRange {
    min: f64,
    max: f64,
}

impl ValueRange {
    pub fn new(min: f64, max: f64) -> Result<ValueRange> {
        if !min.is_finite() || !max.is_finite() || min > max {
            return Err(IoError::invalid(
                "value range",
                format!("[{min}, {max}]"),
                "accepted: finite bounds with min <= max",
            ));
        }
        Ok(ValueRange { min, max })
    }

    /// The measured min and max of the data; non-finite values are skipped, as they cannot be
    /// a bound. Errors when no value is finite.
    pub fn measure(data: &[f32]) -> Result<ValueRange> {
        let mut lo = f32::INFINITY;
        let mut hi = f32::NEG_INFINITY;
        for &v in data.iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
        if lo > hi {
            return Err(IoError::invalid(
                "image data",
                format!("of {} values, none finite", data.len()),
                "measuring a value range needs at least one finite value",
            ));
        }
        Ok(ValueRange { min: lo as f64, max: hi as f64 })
    }

    pub fn min(&self) -> f64 {
        self.min
    }

    pub fn max(&self) -> f64 {
        self.max
    }

    /// The position of `v` in the range, clamped to `[0, 1]`; NaN maps to 0.
    pub fn to_unit(&self, v: f32) -> f64 {
        let span = self.max - self.min;
        if span <= 0.0 {
            return 0.0; // constant image: avoid 0/0
        }
        let t = (v as f64 - self.min) / span;
        if t.is_nan() {
            0.0
        } else {
            t.clamp(0.0, 1.0)
        }
    }

    /// Quantise `v` to `0..=levels`: `round(t * levels)`.
    pub fn quantise(&self, v: f32, levels: u32) -> u32 {
        (self.to_unit(v) * levels as f64).round() as u32
    }

    /// The value a stored level stands for: `min + q / levels * (max - min)`.
    pub fn dequantise(&self, q: u32, levels: u32) -> f32 {
        (self.min + q as f64 / levels as f64 * (self.max - self.min)) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantise_ends_and_clamps() {
        let r = ValueRange::new(-1.0, 1.0).unwrap();
        assert_eq!(r.quantise(-1.0, 255), 0);
        assert_eq!(r.quantise(1.0, 255), 255);
        assert_eq!(r.quantise(0.0, 65535), 32768); // round(32767.5) = 32768
        assert_eq!(r.quantise(-7.0, 65535), 0);
        assert_eq!(r.quantise(7.0, 65535), 65535);
        assert_eq!(r.quantise(f32::NAN, 255), 0);
        assert_eq!(r.dequantise(0, 255), -1.0);
        assert_eq!(r.dequantise(255, 255), 1.0);
    }

    #[test]
    fn constant_range_does_not_divide_by_zero() {
        let r = ValueRange::measure(&[0.25; 9]).unwrap();
        assert_eq!((r.min(), r.max()), (0.25, 0.25));
        assert_eq!(r.quantise(0.25, 65535), 0);
        assert_eq!(r.dequantise(0, 65535), 0.25);
    }

    #[test]
    fn measure_skips_non_finite_and_rejects_none() {
        let r = ValueRange::measure(&[f32::NAN, -2.0, 3.0, f32::INFINITY]).unwrap();
        assert_eq!((r.min(), r.max()), (-2.0, 3.0));
        assert!(ValueRange::measure(&[]).is_err());
        assert!(ValueRange::measure(&[f32::NAN]).is_err());
    }

    #[test]
    fn new_rejects_bad_bounds() {
        let e = ValueRange::new(1.0, -1.0).unwrap_err().to_string();
        assert!(e.contains("[1, -1]") && e.contains("min <= max"), "{e}");
        assert!(ValueRange::new(f64::NAN, 1.0).is_err());
        assert!(ValueRange::new(0.0, f64::INFINITY).is_err());
    }
}
