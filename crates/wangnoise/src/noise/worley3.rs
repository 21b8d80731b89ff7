//! Worley noise in 3D (Worley 1996 defines it in any dimension): feature points scattered over
//! a grid of cubic cells, `F_n` the distance to the `n`-th nearest.
//!
//! The 2D noise's rules, one axis up: a cell's points follow its *key* (a generator seeded
//! with `pcg4d(key, seed)`), so Wang addressing applies unchanged; Poisson or fixed counts;
//! the search is exact up to the reach `R` and clamped there ([`reach3`]): the `(2R + 1)^3`
//! cells around the point, the 3x3x3 block first, then shell `r = 2..=R` only while the needed
//! distance may exceed the shell's gap (`worley_search::ring_gap_sides`, which bounds every
//! metric). Distances are in cell units.

use super::worley::{
    point_count, Pcg, WorleyConstants, WorleyMetric, WorleyNoise, WorleyOutput, MAX_POINTS, MIN_POINTS,
};
use super::worley_search::{may_improve, nth, poisson_below, ring_gap_sides, CLAMP_PROBABILITY};
use super::Noise3;
use crate::address::{Address3, Reach};
use crate::error::Result;
use crate::hash::{pcg2d, pcg4d};

/// The reach `R` in cells of 3D Worley noise: the least `R` for which the 4 nearest feature
/// points lie within `R`, always (fixed counts) or but for a probability of
/// [`CLAMP_PROBABILITY`] (Poisson: `P(N < 4)` for `N` Poisson with mean `points * |B(R)|`, the
/// metric's ball volume: Euclidean `4/3 pi R^3`, Manhattan `4/3 R^3`, Chebyshev `8 R^3`).
/// Fixed count `k`: with `k >= 4` the point's own cell holds 4 points, all nearer than its
/// farthest corner (Euclidean `sqrt 3`, Manhattan 3, Chebyshev 1); else its own cell and the 6
/// beside it do (at most `ceil(4 / k) <= 4` cells), nearer than `sqrt 6`, 4 and 2.
pub fn reach3(points: f64, poisson: bool, metric: WorleyMetric) -> u32 {
    if !poisson {
        return match (metric, points >= 4.0) {
            (WorleyMetric::Euclidean, true) => 2,
            (WorleyMetric::Euclidean, false) => 3,
            (WorleyMetric::Manhattan, true) => 3,
            (WorleyMetric::Manhattan, false) => 4,
            (WorleyMetric::Chebyshev, true) => 1,
            (WorleyMetric::Chebyshev, false) => 2,
        };
    }
    let volume = match metric {
        WorleyMetric::Euclidean => 4.0 / 3.0 * std::f64::consts::PI,
        WorleyMetric::Manhattan => 4.0 / 3.0,
        WorleyMetric::Chebyshev => 8.0,
    };
    let points = points.clamp(MIN_POINTS, MAX_POINTS);
    let mut r = 1u32;
    while r < 64 && poisson_below(points * volume * (r as f64).powi(3), 4) > CLAMP_PROBABILITY {
        r += 1;
    }
    r
}

/// One feature point in its cell's units, and its id.
#[derive(Debug, Clone, Copy)]
struct Feature3 {
    p: [f32; 3],
    id: f32,
}

/// Worley noise on a grid of cubic cells: the 2D noise's constants with the 3D reach.
#[derive(Debug, Clone)]
pub struct WorleyNoise3 {
    c: WorleyConstants,
    /// Index of the distance the output needs (`F_{nth + 1}`), which decides the early exit.
    nth: usize,
}

impl WorleyNoise3 {
    /// `points` per cell: the Poisson mean when `poisson`, else the exact count; the 2D noise's
    /// checks and messages.
    pub fn new(points: f64, poisson: bool, metric: WorleyMetric, output: WorleyOutput, seed: u32) -> Result<Self> {
        let c = WorleyConstants {
            reach: reach3(points, poisson, metric),
            ..WorleyNoise::new(points, poisson, metric, output, seed)?.constants()
        };
        Ok(WorleyNoise3 { c, nth: nth(output) - 1 })
    }

    /// The numbers the evaluation reads, as the 2D noise's (the shader library's `WnWorley`).
    pub fn constants(&self) -> WorleyConstants {
        self.c
    }

    /// How far it reaches: [`reach3`] cells.
    pub fn reach(&self) -> Reach {
        Reach::Cells { cells: self.c.reach }
    }

    /// Appends the feature points of the cell with this key.
    fn features(&self, key: [i32; 3], out: &mut Vec<Feature3>) {
        let h = pcg4d([key[0] as u32, key[1] as u32, key[2] as u32, self.c.seed]);
        let mut rng = Pcg(h[0]);
        let n = point_count(&mut rng, self.c.exp_neg_mean, self.c.count);
        for k in 0..n {
            let p = [rng.uniform(), rng.uniform(), rng.uniform()];
            let id = (pcg2d([h[1], k])[0] >> 8) as f32 * (1.0 / 16777216.0);
            out.push(Feature3 { p, id });
        }
    }

    #[inline]
    fn dist(&self, d: [f32; 3]) -> f32 {
        match self.c.metric {
            WorleyMetric::Euclidean => (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt(),
            WorleyMetric::Manhattan => d[0].abs() + d[1].abs() + d[2].abs(),
            WorleyMetric::Chebyshev => d[0].abs().max(d[1].abs()).max(d[2].abs()),
        }
    }
}

/// The cells at Chebyshev cell distance exactly `r` (`r = 1`: the 26 around the centre; the
/// centre itself for `r = 0`), z, then y, then x ascending.
fn shell(r: i32) -> impl Iterator<Item = [i32; 3]> {
    (-r..=r).flat_map(move |k| {
        (-r..=r).flat_map(move |j| (-r..=r).map(move |i| [i, j, k]).filter(move |c| c.iter().any(|v| v.abs() == r)))
    })
}

impl Noise3 for WorleyNoise3 {
    fn eval3<A: Address3>(&self, addr: &A, cell: [i32; 3], frac: [f32; 3]) -> f32 {
        let mut best = [self.c.reach as f32; 4];
        let mut best_id = 0.0f32;
        let mut pts = Vec::with_capacity(16);
        let side = frac.map(|f| f.min(1.0 - f));
        let (sx, syz) = (side[0], side[1].min(side[2]));
        for r in 0..=self.c.reach as i32 {
            if r >= 2 && !may_improve(best[self.nth], ring_gap_sides(r as u32, sx, syz), false) {
                break;
            }
            for d in shell(r) {
                pts.clear();
                self.features(addr.key(cell[0] + d[0], cell[1] + d[1], cell[2] + d[2]), &mut pts);
                for f in &pts {
                    let v = self.dist([0, 1, 2].map(|a| frac[a] - d[a] as f32 - f.p[a]));
                    if v < best[3] {
                        let mut i = 3;
                        while i > 0 && v < best[i - 1] {
                            best[i] = best[i - 1];
                            i -= 1;
                        }
                        best[i] = v;
                        if i == 0 {
                            best_id = f.id;
                        }
                    }
                }
            }
        }
        match self.c.output {
            WorleyOutput::F1 => best[0],
            WorleyOutput::F2 => best[1],
            WorleyOutput::F3 => best[2],
            WorleyOutput::F4 => best[3],
            WorleyOutput::F2MinusF1 => best[1] - best[0],
            WorleyOutput::CellId => best_id,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::address::Unbounded;
    use crate::hash::SplitMix64;

    /// The early exit never changes the value: equal to a brute-force search of every cell
    /// within the reach, for every metric, output and count kind.
    #[test]
    fn equals_the_full_window() {
        let mut rng = SplitMix64::new(5);
        for metric in [WorleyMetric::Euclidean, WorleyMetric::Manhattan, WorleyMetric::Chebyshev] {
            for (points, poisson) in [(2.0, true), (0.3, true), (1.0, false), (4.0, false)] {
                for output in [WorleyOutput::F1, WorleyOutput::F2, WorleyOutput::F4, WorleyOutput::CellId] {
                    let n = WorleyNoise3::new(points, poisson, metric, output, 3).unwrap();
                    let r = n.c.reach as i32;
                    for _ in 0..40 {
                        let cell = [0; 3].map(|_| rng.below(100) as i32 - 50);
                        let frac = [0; 3].map(|_| rng.below(1 << 20) as f32 / (1 << 20) as f32);
                        let mut all: Vec<(f32, f32)> = Vec::new();
                        for k in -r..=r {
                            for j in -r..=r {
                                for i in -r..=r {
                                    let mut pts = Vec::new();
                                    n.features([cell[0] + i, cell[1] + j, cell[2] + k], &mut pts);
                                    let d = [i, j, k];
                                    for f in pts {
                                        all.push((n.dist([0, 1, 2].map(|a| frac[a] - d[a] as f32 - f.p[a])), f.id));
                                    }
                                }
                            }
                        }
                        all.sort_by(|a, b| a.0.total_cmp(&b.0));
                        let d = |q: usize| all.get(q).map_or(r as f32, |v| v.0.min(r as f32));
                        let want = match output {
                            WorleyOutput::F1 => d(0),
                            WorleyOutput::F2 => d(1),
                            WorleyOutput::F4 => d(3),
                            _ => all.first().filter(|v| v.0 < r as f32).map_or(0.0, |v| v.1),
                        };
                        assert_eq!(n.eval3(&Unbounded, cell, frac), want, "{metric:?} {points} {output:?}");
                    }
                }
            }
        }
    }

    #[test]
    fn reach_grows_as_points_thin_out() {
        let e = |p| reach3(p, true, WorleyMetric::Euclidean);
        assert_eq!(e(2.0), 2);
        assert!(e(0.1) > e(2.0) && e(0.01) > e(0.1));
        assert_eq!(reach3(1.0, false, WorleyMetric::Manhattan), 4);
        let e = WorleyNoise3::new(0.5, false, WorleyMetric::Euclidean, WorleyOutput::F1, 0).unwrap_err();
        assert!(e.to_string().contains("whole number"), "{e}");
    }

    #[test]
    fn shells_hold_their_cells_once() {
        for r in 0..4 {
            let n = shell(r).count() as i32;
            assert_eq!(n, if r == 0 { 1 } else { (2 * r + 1).pow(3) - (2 * r - 1).pow(3) });
        }
    }
}
