//! How far Worley noise searches, and in which order.
//!
//! The search covers the `(2R + 1)^2` cells around a point's cell, where `R` is the noise's
//! reach: the 3x3 block first, then ring `r = 2..=R` (the cells at Chebyshev cell distance `r`)
//! only while the `n`-th distance found may exceed [`ring_gap`], the least distance from the
//! point to any cell of ring `r` or beyond. Every point outside the window is at least `R` away
//! in every metric (its cell is more than `R` cells off along some axis), and the distances
//! start at `R`, so the result is `min(true F_n, R)` exactly: continuous and 1-Lipschitz, and
//! the true `F_n` wherever that is below `R`. `R` is chosen so that `F_n >= R` practically
//! never happens ([`reach`]).

use super::worley::{WorleyMetric, WorleyOutput};

/// Largest probability, at a point, that the `n`-th nearest feature point lies `R` or more
/// away, for Poisson counts (where `R` reaches it, the output is `R` instead of `F_n`).
pub const CLAMP_PROBABILITY: f64 = 1e-6;

/// Below this the skipped rings are safe despite f32 rounding: a computed distance differs
/// from the exact one by far less (it is a few ulps of at most `R + 1 <= 64`).
const GAP_MARGIN: f32 = 1.0 / 1024.0;

/// Which distance the output needs: 1 for F1 and the cell id, 2 for F2 and F2 - F1, ...
pub fn nth(output: WorleyOutput) -> usize {
    match output {
        WorleyOutput::F1 | WorleyOutput::CellId => 1,
        WorleyOutput::F2 | WorleyOutput::F2MinusF1 => 2,
        WorleyOutput::F3 => 3,
        WorleyOutput::F4 => 4,
    }
}

/// The reach `R` in cells (also the clamp of the distances) for `points` per cell, a Poisson
/// mean when `poisson`, else a fixed count (whole, at least 1).
///
/// Poisson: the points form a Poisson process of intensity `points` per cell area, so
/// `P(F_n >= R) = P(N < n)` for `N` Poisson with mean `points * |B(R)|`, where `|B(R)|` is the
/// area of the metric's ball of radius `R` (Euclidean `pi R^2`, Manhattan `2 R^2`, Chebyshev
/// `4 R^2`); `R` is the least whole number with that below [`CLAMP_PROBABILITY`]. Fixed
/// count `k`: the point's own cell holds `k` points, all nearer than its diameter (Euclidean
/// `sqrt 2`, Manhattan 2, Chebyshev 1), and the 2x2 cells on the point's side hold `4k`, all
/// nearer than 2.13, 3 and 1.5; so `F_n < R` always with `R` = 2, 2, 1 for `n <= k` and 3, 3,
/// 2 for `n <= 4k`: never clamped.
pub fn reach(points: f64, poisson: bool, metric: WorleyMetric, output: WorleyOutput) -> u32 {
    let n = nth(output);
    if !poisson {
        let own_cell = n as f64 <= points;
        return match (metric, own_cell) {
            (WorleyMetric::Chebyshev, true) => 1,
            (WorleyMetric::Chebyshev, false) => 2,
            (_, true) => 2,
            (_, false) => 3,
        };
    }
    let area = match metric {
        WorleyMetric::Euclidean => std::f64::consts::PI,
        WorleyMetric::Manhattan => 2.0,
        WorleyMetric::Chebyshev => 4.0,
    };
    let mut r = 1u32;
    while poisson_below(points * area * (r * r) as f64, n) > CLAMP_PROBABILITY {
        r += 1;
    }
    r
}

/// `P(N < n)` for `N` Poisson with mean `mu`.
fn poisson_below(mu: f64, n: usize) -> f64 {
    let (mut sum, mut term) = (0.0, 1.0);
    for k in 0..n {
        sum += term;
        term *= mu / (k + 1) as f64;
    }
    (-mu).exp() * sum
}

/// The cells of ring `r >= 1` (Chebyshev cell distance `r`) as offsets, row by row.
pub fn ring(r: i32) -> impl Iterator<Item = (i32, i32)> {
    (-r..=r).flat_map(move |dj| {
        let edge = dj == -r || dj == r;
        let step = if edge { 1 } else { 2 * r as usize };
        (-r..=r).step_by(step).map(move |di| (di, dj))
    })
}

/// A lower bound, safe under f32 rounding, on the distance (every metric) from the point at
/// offset `(fx, fy)` in its cell to any feature point of ring `r >= 2` or beyond: ring `r`
/// starts `r - 1` cells past the point's cell border, whose nearest side is `min(fx, 1 - fx,
/// fy, 1 - fy)` away.
#[inline(always)]
pub fn ring_gap(r: u32, fx: f32, fy: f32) -> f32 {
    let side = fx.min(1.0 - fx).min(fy.min(1.0 - fy));
    (r - 1) as f32 + side - GAP_MARGIN
}

/// Whether a point whose least distance so far is `d` (squared when `squared`) may find a
/// nearer one at `gap` or beyond.
#[inline(always)]
pub fn may_improve(d: f32, gap: f32, squared: bool) -> bool {
    if squared {
        d > gap * gap
    } else {
        d > gap
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rings_hold_their_cells_once_row_by_row() {
        for r in 1..6 {
            let cells: Vec<(i32, i32)> = ring(r).collect();
            assert_eq!(cells.len(), 8 * r as usize);
            assert!(cells.iter().all(|&(i, j)| i.abs().max(j.abs()) == r));
            assert!(cells.windows(2).all(|w| (w[0].1, w[0].0) < (w[1].1, w[1].0)), "row by row");
        }
    }

    #[test]
    fn reach_follows_the_poisson_tail() {
        for metric in [WorleyMetric::Euclidean, WorleyMetric::Manhattan, WorleyMetric::Chebyshev] {
            for output in [WorleyOutput::F1, WorleyOutput::F2, WorleyOutput::F4] {
                for points in [0.01, 0.05, 0.5, 1.0, 2.0, 9.0, 64.0] {
                    let r = reach(points, true, metric, output);
                    let area = |r: u32| {
                        let r2 = (r * r) as f64;
                        match metric {
                            WorleyMetric::Euclidean => std::f64::consts::PI * r2,
                            WorleyMetric::Manhattan => 2.0 * r2,
                            WorleyMetric::Chebyshev => 4.0 * r2,
                        }
                    };
                    let p = |r| poisson_below(points * area(r), nth(output));
                    assert!(p(r) <= CLAMP_PROBABILITY, "{metric:?} {output:?} {points}: R {r}");
                    assert!(r == 1 || p(r - 1) > CLAMP_PROBABILITY, "{metric:?} {output:?} {points}: R {r} not least");
                }
            }
        }
        // The default (Poisson mean 2, Euclidean F1) reaches 2 cells; more points reach less.
        assert_eq!(reach(2.0, true, WorleyMetric::Euclidean, WorleyOutput::F1), 2);
        assert_eq!(reach(64.0, true, WorleyMetric::Euclidean, WorleyOutput::F4), 1);
        // P(N < 2) for mean 3: e^-3 (1 + 3).
        assert!((poisson_below(3.0, 2) - 4.0 * (-3.0f64).exp()).abs() < 1e-15);
    }
}
