//! Seam statistics (invariant 2): jumps between neighbouring pixels across tile seams against
//! jumps inside tiles.

use super::ImageRef;
use crate::error::{Error, Result};

/// Mean and largest `|f(p) - f(q)|` over horizontally and vertically neighbouring pixel pairs
/// `(p, q)`, split by whether a tile seam lies between them.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SeamStats {
    /// Mean jump across a seam (0 without such pairs).
    pub seam_mean: f64,
    /// Largest jump across a seam.
    pub seam_max: f64,
    /// Pairs with a seam between them.
    pub seam_pairs: u64,
    /// Mean jump inside tiles (0 without such pairs).
    pub inner_mean: f64,
    /// Largest jump inside tiles.
    pub inner_max: f64,
    /// Pairs inside a tile.
    pub inner_pairs: u64,
}

impl SeamStats {
    /// `seam_mean / inner_mean`: about 1 where seams are invisible.
    pub fn mean_ratio(&self) -> f64 {
        self.seam_mean / self.inner_mean
    }
    /// `seam_max / inner_max`.
    pub fn max_ratio(&self) -> f64 {
        self.seam_max / self.inner_max
    }
    /// The seam test of invariant 2 with tolerance `t`: both ratios at most `t` (1.5 in the
    /// invariant tests: a broken edge rule gives jumps of the size of the whole value range).
    pub fn seamless(&self, t: f64) -> bool {
        self.seam_mean <= t * self.inner_mean && self.seam_max <= t * self.inner_max
    }
}

/// Seam statistics of an image whose top-left pixel is plane pixel `(x0, y0)` on a grid of
/// `tile`-pixel tiles (seams where `x` or `y` is a multiple of `tile`).
pub fn seam_stats(img: ImageRef<'_>, tile: usize, x0: i64, y0: i64) -> Result<SeamStats> {
    let (w, h, d) = (img.width(), img.height(), img.data());
    if tile < 2 || (tile >= w && tile >= h) {
        return Err(Error::invalid(
            "seam statistics tile size",
            tile,
            format!("accepted: at least 2 and smaller than the image ({w}x{h}), so both kinds of pair exist"),
        ));
    }
    let t = tile as i64;
    let (mut s_sum, mut s_n, mut s_max) = (0.0f64, 0u64, 0.0f64);
    let (mut i_sum, mut i_n, mut i_max) = (0.0f64, 0u64, 0.0f64);
    for y in 0..h {
        let row = &d[y * w..(y + 1) * w];
        let seam_below = (y0 + y as i64 + 1).rem_euclid(t) == 0;
        for x in 0..w {
            let v = row[x] as f64;
            let mut add = |seam: bool, q: f32| {
                let j = (q as f64 - v).abs();
                if seam {
                    s_sum += j;
                    s_n += 1;
                    s_max = s_max.max(j);
                } else {
                    i_sum += j;
                    i_n += 1;
                    i_max = i_max.max(j);
                }
            };
            if x + 1 < w {
                add((x0 + x as i64 + 1).rem_euclid(t) == 0, row[x + 1]);
            }
            if y + 1 < h {
                add(seam_below, d[(y + 1) * w + x]);
            }
        }
    }
    let mean = |s: f64, n: u64| if n > 0 { s / n as f64 } else { 0.0 };
    Ok(SeamStats {
        seam_mean: mean(s_sum, s_n),
        seam_max: s_max,
        seam_pairs: s_n,
        inner_mean: mean(i_sum, i_n),
        inner_max: i_max,
        inner_pairs: i_n,
    })
}
