//! Periodic patterns of the pixel position. A pattern whose period divides the tile size is
//! the same in every tile and across every seam, so it is itself a Wang map of any layout
//! (the paper's §6): the map pixel a plane pixel reads has the same position modulo the tile.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};

/// A pattern and its parameters, in pixels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Pattern {
    /// 1 inside bricks, 0 in the mortar, a smooth bevel between: bricks of `width x height`
    /// pixels, mortar joints `mortar` pixels wide, every other row shifted by `offset` (a
    /// fraction of the width; a whole number of pixels). Period `(width, height)`, or
    /// `(width, 2 height)` with an offset.
    Bricks {
        /// Brick width in pixels, mortar included.
        width: u32,
        /// Brick height in pixels, mortar included.
        height: u32,
        /// Mortar joint width in pixels (default 4).
        #[serde(default = "default_mortar")]
        mortar: f64,
        /// Width in pixels of the rise from mortar to brick (default 0: a hard edge).
        #[serde(default)]
        bevel: f64,
        /// Shift of every other row, as a fraction of the width in `[0, 1)` (default 0.5).
        #[serde(default = "default_offset")]
        offset: f64,
    },
    /// `0.5 + 0.5 sin(2 pi x / period)` along `axis` ("x" or "y") at pixel centres.
    Stripes {
        /// The period in pixels.
        period: u32,
        /// The axis the value varies along (default x).
        #[serde(default)]
        axis: Axis,
    },
    /// Squares of `size` pixels, alternately 0 and 1. Period `2 size`.
    Checker {
        /// The side of a square in pixels.
        size: u32,
    },
}

fn default_mortar() -> f64 {
    4.0
}
fn default_offset() -> f64 {
    0.5
}

/// An axis of the image.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Axis {
    /// Horizontal (columns).
    #[default]
    X,
    /// Vertical (rows).
    Y,
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    if e1 <= e0 {
        return if x < e0 { 0.0 } else { 1.0 };
    }
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

impl Pattern {
    /// Period in pixels along x and y.
    pub fn period(&self) -> (u32, u32) {
        match *self {
            Pattern::Bricks { width, height, offset, .. } => {
                let shifted = (offset * width as f64).round() as u32 % width.max(1) != 0;
                (width, if shifted { 2 * height } else { height })
            }
            Pattern::Stripes { period, axis: Axis::X } => (period, 1),
            Pattern::Stripes { period, axis: Axis::Y } => (1, period),
            Pattern::Checker { size } => (2 * size, 2 * size),
        }
    }

    /// Checks the parameters, and that the period divides `tile_size`.
    pub fn check(&self, name: &str, tile_size: u32) -> Result<()> {
        let bad = |what: String| Error::invalid("recipe pattern", format!("'{name}'"), what);
        match *self {
            Pattern::Bricks { width, height, mortar, bevel, offset } => {
                if width == 0 || height == 0 {
                    return Err(bad("bricks need a width and height of at least 1 pixel".into()));
                }
                if !(mortar.is_finite() && mortar >= 0.0 && bevel.is_finite() && bevel >= 0.0) {
                    return Err(bad("mortar and bevel must be finite numbers of pixels >= 0".into()));
                }
                let shift = offset * width as f64;
                if !(offset.is_finite() && (0.0..1.0).contains(&offset)) || (shift - shift.round()).abs() > 1e-4 {
                    return Err(bad(format!(
                        "offset {offset} must lie in [0, 1) and shift rows by a whole number of pixels (offset * width {width})"
                    )));
                }
            }
            Pattern::Stripes { period, .. } if period == 0 => return Err(bad("a period of at least 1 pixel".into())),
            Pattern::Checker { size } if size == 0 => return Err(bad("a size of at least 1 pixel".into())),
            _ => {}
        }
        let (px, py) = self.period();
        if tile_size % px != 0 || tile_size % py != 0 {
            return Err(bad(format!(
                "its period {px}x{py} pixels does not divide the tile size {tile_size}, so it would not be the same in every tile"
            )));
        }
        Ok(())
    }

    /// Value at pixel `(x, y)` (its centre); depends on `(x, y)` modulo the period only.
    pub fn value(&self, x: i64, y: i64) -> f32 {
        match *self {
            Pattern::Bricks { width, height, mortar, bevel, offset } => {
                let (w, h) = (width as i64, height as i64);
                let row = y.div_euclid(h);
                let shift = if row.rem_euclid(2) == 1 { (offset * width as f64).round() as i64 } else { 0 };
                let u = (x + shift).rem_euclid(w) as f32 + 0.5;
                let v = y.rem_euclid(h) as f32 + 0.5;
                let d = u.min(width as f32 - u).min(v).min(height as f32 - v);
                smoothstep((mortar * 0.5) as f32, (mortar * 0.5 + bevel) as f32, d)
            }
            Pattern::Stripes { period, axis } => {
                let p = if axis == Axis::X { x } else { y };
                let t = (p.rem_euclid(period as i64) as f64 + 0.5) / period as f64;
                (0.5 + 0.5 * (std::f64::consts::TAU * t).sin()) as f32
            }
            Pattern::Checker { size } => {
                let s = size as i64;
                ((x.div_euclid(s) + y.div_euclid(s)).rem_euclid(2)) as f32
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periods_and_divisibility() {
        let b = Pattern::Bricks { width: 64, height: 32, mortar: 4.0, bevel: 2.0, offset: 0.5 };
        assert_eq!(b.period(), (64, 64));
        assert!(b.check("b", 128).is_ok());
        let e = b.check("b", 96).unwrap_err().to_string();
        assert!(e.contains("'b'") && e.contains("64x64") && e.contains("96"), "{e}");
        for y in -70..70 {
            for x in -70..70 {
                assert_eq!(b.value(x, y), b.value(x + 64, y + 128));
            }
        }
        assert_eq!(b.value(0, 0), 0.0); // mortar corner
        assert_eq!(b.value(32, 16), 1.0); // brick middle
        assert_eq!(Pattern::Checker { size: 8 }.period(), (16, 16));
        assert!(Pattern::Stripes { period: 0, axis: Axis::Y }.check("s", 128).is_err());
    }
}
