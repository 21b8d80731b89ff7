//! How far Worley noise searches, and in which order.
//!
//! The search covers the `(2R + 1)^2` cells around a point's cell, where `R` is the noise's
//! reach: the 3x3 block first, then ring `r = 2..=R` (the cells at Chebyshev cell distance `r`)
//! only while the `n`-th distance found may exceed [`ring_gap`], the least distance from the
//! point to any cell of ring `r` or beyond. Every point outside the window is at least `R` away
//! in every metric (its cell is more than `R` cells off along some axis), and the distances
//! start at `R`, so the result is `min(true F_n, R)` exactly: continuous and 1-Lipschitz, and
//! the true `F_n` wherever that is below `R`. `R` is chosen so that `F_4 >= R` practically
//! never happens ([`reach`]); it depends on the density and the metric, not on the output, so
//! every output of one set of points has the same reach, band and Wang keys.

use super::worley::{WorleyMetric, WorleyOutput, MAX_POINTS, MIN_POINTS};
use crate::error::{Error, Result};

/// Largest probability, at a point, that the 4th nearest feature point lies `R` or more away,
/// for Poisson counts (where `F_n` reaches `R`, the output is `R` instead).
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
/// mean when `poisson`, else a fixed count (whole, at least 1): the least `R` for which the
/// 4 nearest feature points (every output needs at most `F_4`) lie within `R`, always (fixed
/// counts) or but for a probability of [`CLAMP_PROBABILITY`] (Poisson).
///
/// Poisson: the points form a Poisson process of intensity `points` per cell area, so
/// `P(F_4 >= R) = P(N < 4)` for `N` Poisson with mean `points * |B(R)|`, where `|B(R)|` is the
/// area of the metric's ball of radius `R` (Euclidean `pi R^2`, Manhattan `2 R^2`, Chebyshev
/// `4 R^2`). Fixed count `k`: any `ceil(4 / k)` cells hold 4 points, and for every point of a
/// cell the `q` cells whose farthest corner is nearest lie within (measured over a grid of
/// points, `q` = 1, 2, 4): Euclidean 1.42, 1.59, 1.84; Manhattan 2, 2, 2.5; Chebyshev 1, 1.5,
/// 1.5; so `R` = 2; 2 (3 for `k = 1`); 1 for `k >= 4` (else 2), and the clamp never acts.
pub fn reach(points: f64, poisson: bool, metric: WorleyMetric) -> u32 {
    if !poisson {
        return match metric {
            WorleyMetric::Euclidean => 2,
            WorleyMetric::Manhattan if points < 2.0 => 3,
            WorleyMetric::Manhattan => 2,
            WorleyMetric::Chebyshev if points < 4.0 => 2,
            WorleyMetric::Chebyshev => 1,
        };
    }
    let area = match metric {
        WorleyMetric::Euclidean => std::f64::consts::PI,
        WorleyMetric::Manhattan => 2.0,
        WorleyMetric::Chebyshev => 4.0,
    };
    // Densities outside the accepted range (refused by `WorleyNoise::new`) still end the loop.
    let points = points.clamp(MIN_POINTS, MAX_POINTS);
    let mut r = 1u32;
    while r < 64 && poisson_below(points * area * (r * r) as f64, 4) > CLAMP_PROBABILITY {
        r += 1;
    }
    r
}

/// Refuses Wang tiles of `tile_size` pixels and `cell`-pixel cells that cannot hold the band
/// (`band`, default the reach) along both edges and a cell between them: with `2 * band` cells
/// every cell of a tile is a corner cell, keyed alike in every tile, and all tiles are the same.
pub fn check_tile(
    points: f64,
    poisson: bool,
    metric: WorleyMetric,
    tile_size: u32,
    cell: u32,
    band: Option<u32>,
) -> Result<()> {
    if cell == 0 || tile_size % cell != 0 {
        return Ok(()); // The addressing refuses it, with its own message.
    }
    let r = reach(points, poisson, metric);
    let band = band.unwrap_or(r).max(r);
    let need = 2 * band + 1;
    if tile_size / cell >= need {
        return Ok(());
    }
    let metric = format!("{metric:?}").to_lowercase();
    let count = if poisson { "a Poisson mean of" } else { "exactly" };
    Err(Error::invalid(
        "tile size",
        tile_size,
        format!(
            "worley with {count} {points} points per cell ({metric}) reaches {r} cells (docs/noises.md), so a tile \
             must hold {need} cells (its band of {band} along both edges and one between) and holds {} of {cell} px: \
             use tiles of at least {} px, cells of at most {} px or more points per cell",
            tile_size / cell,
            need * cell,
            tile_size / need
        ),
    ))
}

/// `P(N < n)` for `N` Poisson with mean `mu`.
pub(super) fn poisson_below(mu: f64, n: usize) -> f64 {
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
    ring_gap_sides(r, fx.min(1.0 - fx), fy.min(1.0 - fy))
}

/// [`ring_gap`] from the point's distances to its cell's nearer side along each axis.
#[inline(always)]
pub fn ring_gap_sides(r: u32, side_x: f32, side_y: f32) -> f32 {
    (r - 1) as f32 + side_x.min(side_y) - GAP_MARGIN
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
    fn tiles_must_hold_both_bands_and_a_cell() {
        let e = |tile, cell, band| check_tile(2.0, true, WorleyMetric::Euclidean, tile, cell, band);
        // Reach 2: 5 cells a tile at least.
        let msg = e(128, 32, None).unwrap_err().to_string();
        assert!(msg.contains("tile size 128") && msg.contains("reaches 2 cells") && msg.contains("5 cells"), "{msg}");
        assert!(msg.contains("at least 160 px") && msg.contains("at most 25 px"), "{msg}");
        assert!(e(160, 32, None).is_ok() && e(128, 16, None).is_ok());
        // A wider band needs more.
        assert!(e(128, 16, Some(4)).is_err() && e(144, 16, Some(4)).is_ok());
    }

    #[test]
    fn rings_hold_their_cells_once_row_by_row() {
        for r in 1..6 {
            let cells: Vec<(i32, i32)> = ring(r).collect();
            assert_eq!(cells.len(), 8 * r as usize);
            assert!(cells.iter().all(|&(i, j)| i.abs().max(j.abs()) == r));
            assert!(cells.windows(2).all(|w| (w[0].1, w[0].0) < (w[1].1, w[1].0)), "row by row");
        }
    }

    const METRICS: [WorleyMetric; 3] = [WorleyMetric::Euclidean, WorleyMetric::Manhattan, WorleyMetric::Chebyshev];

    #[test]
    fn reach_follows_the_poisson_tail() {
        for metric in METRICS {
            let area = |r: u32| {
                let r2 = (r * r) as f64;
                match metric {
                    WorleyMetric::Euclidean => std::f64::consts::PI * r2,
                    WorleyMetric::Manhattan => 2.0 * r2,
                    WorleyMetric::Chebyshev => 4.0 * r2,
                }
            };
            for points in [0.01, 0.05, 0.5, 1.0, 2.0, 9.0, 64.0] {
                let r = reach(points, true, metric);
                let p = |r| poisson_below(points * area(r), 4);
                assert!(p(r) <= CLAMP_PROBABILITY, "{metric:?} {points}: R {r}");
                assert!(r == 1 || p(r - 1) > CLAMP_PROBABILITY, "{metric:?} {points}: R {r} not least");
            }
        }
        // The default (Poisson mean 2, Euclidean) reaches 2 cells; more points reach less.
        assert_eq!(reach(2.0, true, WorleyMetric::Euclidean), 2);
        assert_eq!(reach(64.0, true, WorleyMetric::Euclidean), 1);
        assert_eq!(reach(0.01, true, WorleyMetric::Manhattan), 33);
        // Densities the noise refuses still give a reach (the error comes from the noise).
        assert_eq!(reach(0.0, true, WorleyMetric::Euclidean), reach(0.01, true, WorleyMetric::Euclidean));
        assert!(
            reach(-1.0, true, WorleyMetric::Manhattan) <= 64 && reach(f64::NAN, true, WorleyMetric::Euclidean) >= 1
        );
        // P(N < 2) for mean 3: e^-3 (1 + 3).
        assert!((poisson_below(3.0, 2) - 4.0 * (-3.0f64).exp()).abs() < 1e-15);
    }

    /// Fixed counts: from every point of a cell (a fine grid, borders included), the
    /// `ceil(4 / k)` cells whose farthest corner is nearest lie strictly within `R`, so they
    /// hold the 4 nearest points and the clamp never acts; one cell less than `R` would not do.
    #[test]
    fn fixed_counts_hold_four_points_within_the_reach() {
        let n = 240;
        for metric in METRICS {
            for k in 1..=5u32 {
                let cells = 4u32.div_ceil(k) as usize;
                let mut worst = 0.0f64;
                for a in 0..=n {
                    for b in 0..=n {
                        let (px, py) = (a as f64 / n as f64, b as f64 / n as f64);
                        let mut far: Vec<f64> = (-3..=3)
                            .flat_map(|i| (-3..=3).map(move |j| (i as f64, j as f64)))
                            .map(|(i, j)| {
                                let dx = (i - px).abs().max((i + 1.0 - px).abs());
                                let dy = (j - py).abs().max((j + 1.0 - py).abs());
                                match metric {
                                    WorleyMetric::Euclidean => dx.hypot(dy),
                                    WorleyMetric::Manhattan => dx + dy,
                                    WorleyMetric::Chebyshev => dx.max(dy),
                                }
                            })
                            .collect();
                        far.sort_by(f64::total_cmp);
                        worst = worst.max(far[cells - 1]);
                    }
                }
                let r = reach(k as f64, false, metric) as f64;
                // The farthest corner is not part of the cell: `<=` suffices.
                assert!(worst <= r, "{metric:?} k={k}: {worst} > R {r}");
                assert!(worst > r - 1.0, "{metric:?} k={k}: R {r} is not the least ({worst})");
            }
        }
    }
}
