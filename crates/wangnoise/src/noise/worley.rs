//! Worley's cellular texture basis (Worley 1996): feature points scattered over a grid of
//! cells, and `F_n`, the distance to the `n`-th nearest one.
//!
//! Each cell holds a Poisson number of points of a given mean (Knuth's product method, in f32:
//! exact on every GPU, see [`point_count`]) or a fixed count, uniformly placed in the cell. A cell's points come from a small generator
//! (an LCG step with PCG's RXS-M-XS output, Jarzynski & Olano 2020) seeded with
//! `pcg3d(key.x, key.y, seed)`, so they follow the cell's *key* and Wang addressing applies
//! unchanged (the paper's §3.3), with a band of the noise's reach.
//!
//! Distances are in cell units. The search is exact up to the reach `R` (`worley_search`):
//! the value is `min(F_n, R)`, with `R` chosen per density and metric so that the clamp
//! practically never acts (never for fixed counts). The cell id output is a hash of the
//! nearest point's cell key and index within the cell, as a value in `[0, 1)` (0 where no
//! point lies within `R`).

use super::cell_block::{CellBlock, NEIGHBOURS};
use super::worley_search::{may_improve, nth, reach, ring, ring_gap, ring_gap_sides};
use super::{row_columns, split_pixel, Grid, Noise2, Points};
use crate::address::{tile_relative_key, Address2, BatchKeys, Reach, TileBatch};
use crate::error::{Error, Param, Result};
use crate::hash::{pcg2d, pcg3d};
use serde::{Deserialize, Serialize};

/// Distance between a point and a feature point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WorleyMetric {
    /// `sqrt(dx^2 + dy^2)`.
    Euclidean,
    /// `|dx| + |dy|`.
    Manhattan,
    /// `max(|dx|, |dy|)`.
    Chebyshev,
}

/// What the noise returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WorleyOutput {
    /// The distance to the nearest feature point.
    F1,
    /// The distance to the second nearest.
    F2,
    /// The distance to the third nearest.
    F3,
    /// The distance to the fourth nearest.
    F4,
    /// `F2 - F1`: 0 where two feature points are equally near (the Voronoi borders).
    #[serde(rename = "f2-f1")]
    F2MinusF1,
    /// A hash of the nearest point (its cell key and index), in `[0, 1)`: flat cells.
    CellId,
}

impl WorleyMetric {
    /// The names [`WorleyMetric::by_name`] accepts.
    pub const NAMES: &'static [&'static str] = &["euclidean", "manhattan", "chebyshev"];

    /// The metric of this name (one of [`WorleyMetric::NAMES`]).
    pub fn by_name(name: &str) -> Result<Self> {
        Ok(match name {
            "euclidean" => WorleyMetric::Euclidean,
            "manhattan" => WorleyMetric::Manhattan,
            "chebyshev" => WorleyMetric::Chebyshev,
            _ => {
                return Err(Error::invalid(
                    "worley metric",
                    format!("'{name}'"),
                    format!("accepted: {}", Self::NAMES.join(", ")),
                ))
            }
        })
    }

    #[inline]
    fn dist(self, dx: f32, dy: f32) -> f32 {
        match self {
            WorleyMetric::Euclidean => (dx * dx + dy * dy).sqrt(),
            WorleyMetric::Manhattan => dx.abs() + dy.abs(),
            WorleyMetric::Chebyshev => dx.abs().max(dy.abs()),
        }
    }
}

impl WorleyOutput {
    /// The names [`WorleyOutput::by_name`] accepts.
    pub const NAMES: &'static [&'static str] = &["f1", "f2", "f3", "f4", "f2-f1", "cell-id"];

    /// The output of this name (one of [`WorleyOutput::NAMES`]).
    pub fn by_name(name: &str) -> Result<Self> {
        Ok(match name {
            "f1" => WorleyOutput::F1,
            "f2" => WorleyOutput::F2,
            "f3" => WorleyOutput::F3,
            "f4" => WorleyOutput::F4,
            "f2-f1" => WorleyOutput::F2MinusF1,
            "cell-id" => WorleyOutput::CellId,
            _ => {
                return Err(Error::invalid(
                    "worley output",
                    format!("'{name}'"),
                    format!("accepted: {}", Self::NAMES.join(", ")),
                ))
            }
        })
    }
}

/// Documented value range of an output (for encoding). At the default Poisson mean of 2
/// points per cell, 10^6 Euclidean samples have 99.9 % quantiles F1 1.05, F2 1.23, F3 1.38,
/// F4 1.53, F2-F1 0.84, and F1 at most 1.51; the ranges below cover those with headroom,
/// scale by `sqrt(2 / points)` (distances scale with the inverse square root of the density)
/// and are capped by the reach (no distance exceeds it).
pub fn nominal_range(output: WorleyOutput, metric: WorleyMetric, points: f64, poisson: bool) -> (f32, f32) {
    let base = match output {
        WorleyOutput::CellId => return (0.0, 1.0),
        WorleyOutput::F1 => 1.5,
        WorleyOutput::F2 => 1.75,
        WorleyOutput::F3 => 2.0,
        WorleyOutput::F4 => 2.25,
        WorleyOutput::F2MinusF1 => 1.5,
    };
    // Manhattan distances run up to sqrt 2 times the Euclidean ones; Chebyshev never above.
    let m = match metric {
        WorleyMetric::Manhattan => std::f32::consts::SQRT_2,
        _ => 1.0,
    };
    let s = (2.0 / points.max(MIN_POINTS)).sqrt() as f32;
    (0.0, (base * m * s).min(reach(points.max(MIN_POINTS), poisson, metric) as f32))
}

/// Largest mean or fixed number of points per cell.
pub const MAX_POINTS: f64 = 64.0;

/// Smallest Poisson mean: the reach grows as `1 / sqrt(points)` (33 cells at 0.01, Manhattan);
/// sparser points are the same noise at a larger cell size.
pub const MIN_POINTS: f64 = 0.01;

/// One feature point in its cell's units, with its id.
#[derive(Debug, Clone, Copy)]
pub(super) struct Feature {
    x: f32,
    y: f32,
    id: f32,
}

/// The point generator: LCG state, PCG RXS-M-XS output.
pub(super) struct Pcg(pub(super) u32);

/// The generator's state step.
#[inline(always)]
const fn lcg(s: u32) -> u32 {
    s.wrapping_mul(747796405).wrapping_add(2891336453)
}

/// The generator's output for state `s`.
#[inline(always)]
fn rxs_m_xs(s: u32) -> u32 {
    let word = ((s >> ((s >> 28) + 4)) ^ s).wrapping_mul(277803737);
    (word >> 22) ^ word
}

/// `[0, 1)` from an output word, 24 bits, exact in f32.
#[inline(always)]
fn unit24(word: u32) -> f32 {
    // Below 2^24, so the signed conversion (one instruction in vectors) gives the same value.
    ((word >> 8) as i32) as f32 * (1.0 / 16777216.0)
}

/// A cell's number of feature points: the fixed `count`, or a Poisson count by Knuth's product
/// method with threshold `exp(-mean)` rounded to f32 (at most 1024), from the cell's generator
/// (2D and 3D). The factors are the generator's 24-bit uniforms and the product is rounded to
/// f32 at each step: both exact operations in every shading language (a correctly rounded
/// multiply of values exact in f32; the product stays above 2^-126 since the threshold is at
/// least exp(-64)), so a shader draws the same counts with no wider arithmetic.
#[inline]
pub(super) fn point_count(rng: &mut Pcg, exp_neg_mean: Option<f32>, count: u32) -> u32 {
    match exp_neg_mean {
        None => count,
        Some(g) => {
            let mut n = 0;
            let mut t = rng.uniform();
            while t > g && n < 1024 {
                n += 1;
                t *= rng.uniform();
            }
            n
        }
    }
}

impl Pcg {
    #[inline]
    pub(super) fn next(&mut self) -> u32 {
        self.0 = lcg(self.0);
        rxs_m_xs(self.0)
    }
    /// Uniform in `[0, 1)`, 24 bits, exact in f32.
    #[inline]
    pub(super) fn uniform(&mut self) -> f32 {
        unit24(self.next())
    }
}

/// A Worley noise's numbers after every derivation from its parameters: what the evaluation
/// reads (the shader library's blob is written from them, docs/shaders.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorleyConstants {
    /// Knuth's threshold `exp(-mean)` of a Poisson count, rounded to f32; `None` for a fixed
    /// count.
    pub exp_neg_mean: Option<f32>,
    /// The fixed count (the mean, truncated, for a Poisson count: unused there).
    pub count: u32,
    /// The distance metric.
    pub metric: WorleyMetric,
    /// Which distances make the value.
    pub output: WorleyOutput,
    /// The octave's seed, hashed with each cell key to place its points.
    pub seed: u32,
    /// The reach `R` in cells: the search window's half-width and the distances' clamp.
    pub reach: u32,
}

/// Worley noise on a grid of cells; distances in cell units.
#[derive(Debug, Clone)]
pub struct WorleyNoise {
    /// Poisson threshold `exp(-mean)` (f32), or `None` for a fixed count.
    exp_neg_mean: Option<f32>,
    count: u32,
    metric: WorleyMetric,
    output: WorleyOutput,
    seed: u32,
    /// The reach `R` in cells: the search window's half-width and the distances' clamp.
    reach: u32,
    /// Index of the distance the output needs (`F_{nth + 1}`), which decides the early exit.
    nth: usize,
}

impl WorleyNoise {
    /// `points` per cell: the Poisson mean when `poisson`, else the exact count (whole).
    pub fn new(points: f64, poisson: bool, metric: WorleyMetric, output: WorleyOutput, seed: u32) -> Result<Self> {
        if !(points.is_finite() && points >= MIN_POINTS && points <= MAX_POINTS) {
            return Err(Error::param(
                Param::WorleyPoints,
                points,
                format!(
                    "accepted: at least {MIN_POINTS}, at most {MAX_POINTS} (sparser points are the same noise at a \
                     larger cell size, with points x (new cell / old cell)^2 per cell)"
                ),
            ));
        }
        if !poisson && points.fract() != 0.0 {
            return Err(Error::param(
                Param::WorleyPoints,
                points,
                "a fixed count must be a whole number (or use a Poisson mean)",
            ));
        }
        Ok(WorleyNoise {
            exp_neg_mean: poisson.then(|| (-points).exp() as f32),
            count: points as u32,
            metric,
            output,
            seed,
            reach: reach(points, poisson, metric),
            nth: nth(output) - 1,
        })
    }

    /// The numbers the evaluation reads.
    pub fn constants(&self) -> WorleyConstants {
        WorleyConstants {
            exp_neg_mean: self.exp_neg_mean,
            count: self.count,
            metric: self.metric,
            output: self.output,
            seed: self.seed,
            reach: self.reach,
        }
    }

    /// The reach `R` in cells ([`worley_search::reach`](super::worley_search::reach)).
    pub fn reach_cells(&self) -> u32 {
        self.reach
    }

    /// The feature points of the cell with this key, in its cell's units (for reference
    /// implementations in tests and tools).
    pub fn cell_points(&self, key: [i32; 2]) -> Vec<[f32; 2]> {
        let mut v = Vec::new();
        self.features(key, &mut v);
        v.iter().map(|f| [f.x, f.y]).collect()
    }

    /// Appends the feature points of the cell with this key.
    #[inline]
    fn features(&self, key: [i32; 2], out: &mut Vec<Feature>) {
        let h = pcg3d([key[0] as u32, key[1] as u32, self.seed]);
        let mut rng = Pcg(h[0]);
        let n = point_count(&mut rng, self.exp_neg_mean, self.count);
        for k in 0..n {
            let x = rng.uniform();
            let y = rng.uniform();
            let id = (pcg2d([h[1], k])[0] >> 8) as f32 * (1.0 / 16777216.0);
            out.push(Feature { x, y, id });
        }
    }

    /// Folds one point at `(x, y)` in its cell's units into the four nearest so far.
    #[inline]
    fn insert(&self, best: &mut Nearest, f: &Feature, x: f32, y: f32) {
        let d = self.metric.dist(x - f.x, y - f.y);
        if d < best.d[3] {
            let mut i = 3;
            while i > 0 && d < best.d[i - 1] {
                best.d[i] = best.d[i - 1];
                i -= 1;
            }
            best.d[i] = d;
            if i == 0 {
                best.id = f.id;
            }
        }
    }

    #[inline]
    fn value(&self, best: &Nearest) -> f32 {
        let d = best.d;
        match self.output {
            WorleyOutput::F1 => d[0],
            WorleyOutput::F2 => d[1],
            WorleyOutput::F3 => d[2],
            WorleyOutput::F4 => d[3],
            WorleyOutput::F2MinusF1 => d[1] - d[0],
            WorleyOutput::CellId => best.id,
        }
    }

    fn start(&self) -> Nearest {
        Nearest { d: [self.reach as f32; 4], id: 0.0 }
    }

    /// The search of `eval` and `fill_rows`: calls `cell(di, dj, best)` for the 3x3 cells, then
    /// for each ring `r = 2..=R` while the needed distance may still shrink (`worley_search`).
    /// One order for every per-pixel path, so even the cell ids of exact ties agree.
    #[inline]
    fn search(&self, frac: [f32; 2], mut cell: impl FnMut(i32, i32, &mut Nearest)) -> f32 {
        let mut best = self.start();
        for (di, dj) in NEIGHBOURS {
            cell(di, dj, &mut best);
        }
        for r in 2..=self.reach {
            if !may_improve(best.d[self.nth], ring_gap(r, frac[0], frac[1]), false) {
                break;
            }
            for (di, dj) in ring(r as i32) {
                cell(di, dj, &mut best);
            }
        }
        self.value(&best)
    }
}

/// The four smallest distances so far, ascending, and the nearest point's id.
struct Nearest {
    d: [f32; 4],
    id: f32,
}

impl Noise2 for WorleyNoise {
    fn reach(&self) -> Reach {
        Reach::Cells { cells: self.reach }
    }

    fn eval<A: Address2>(&self, addr: &A, cell: [i32; 2], frac: [f32; 2]) -> f32 {
        let mut pts = Vec::with_capacity(16);
        self.search(frac, |di, dj, best| {
            pts.clear();
            self.features(addr.key(cell[0] + di, cell[1] + dj), &mut pts);
            let (x, y) = (frac[0] - di as f32, frac[1] - dj as f32);
            for f in &pts {
                self.insert(best, f, x, y);
            }
        })
    }

    /// F1 (every metric): the 9 keys of every point from [`Address2::keys_around`], then lane
    /// loops over the points per neighbour cell (hash, Poisson count, feature points, least
    /// distance) that vectorize, then the same per ring for the points that need it; other
    /// outputs evaluate per point. Identical to `eval`.
    fn eval_many<A: Address2>(&self, addr: &A, p: &Points, out: &mut [f32]) {
        self.eval_many_at(crate::simd::level(), addr, p, out)
    }

    /// Generates each cell's points once for the block (its cells and a ring of `R`), then
    /// searches them per pixel in the same order as `eval`: identical output.
    fn fill_rows<A: Address2>(&self, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
        let rows = out.len() / grid.width;
        if rows == 0 {
            return;
        }
        let block = CellBlock::for_rows(addr, grid, y, rows, self.reach as i32, |key, v| self.features(key, v));
        let cols: Vec<(i32, f32)> = row_columns(grid);
        if self.output == WorleyOutput::F1 {
            return self.fill_f1(&block, &cols, grid, y, out);
        }
        for (r, row) in out.chunks_mut(grid.width).enumerate() {
            let (cy, fy) = split_pixel(y + r as i64, grid.cell);
            for (o, &(cx, fx)) in row.iter_mut().zip(&cols) {
                *o = self.search([fx, fy], |di, dj, best| {
                    let (x, y) = (fx - di as f32, fy - dj as f32);
                    for f in block.cell(cx + di, cy + dj) {
                        self.insert(best, f, x, y);
                    }
                });
            }
        }
    }
}

/// The 3x3 neighbour cells as offsets, in `eval`'s order.
const OFFSETS: [[i32; 2]; 9] = {
    let mut o = [[0; 2]; 9];
    let mut k = 0;
    while k < 9 {
        o[k] = [NEIGHBOURS[k].0, NEIGHBOURS[k].1];
        k += 1;
    }
    o
};

/// The keys of the batch kernel's lanes for cells `(i[k], j[k])` at `offsets`: the cells
/// themselves where the addressing is the identity, else [`Address2::keys_around`] in `buf`.
fn lane_keys<'a, A: Address2>(
    addr: &A,
    i: &'a [i32],
    j: &'a [i32],
    offsets: &[[i32; 2]],
    buf: &'a mut BatchKeys,
) -> Keys<'a> {
    if A::IDENTITY {
        return Keys { x: i, y: j, relative: true, tiles: None };
    }
    addr.keys_around(i, j, offsets, buf);
    Keys { x: &buf.x, y: &buf.y, relative: false, tiles: None }
}

/// Points per pass of `eval_many` (its scratch stays in L1).
const CHUNK: usize = 256;

/// The chunk's points (or those of a ring's pass) padded to whole groups of [`LANES`].
#[derive(Default)]
struct Batch {
    cx: Vec<i32>,
    cy: Vec<i32>,
    fx: Vec<f32>,
    fy: Vec<f32>,
    /// Least distance so far, squared for Euclidean.
    acc: Vec<f32>,
}

impl Batch {
    /// Points `at` of `from` (indices into its arrays), padded with copies of the last.
    fn gather(&mut self, from: &Batch, at: &[u32]) {
        let len = at.len().div_ceil(LANES) * LANES;
        let last = at[at.len() - 1];
        let idx = at.iter().copied().chain(std::iter::repeat(last)).take(len);
        self.clear();
        for k in idx.map(|k| k as usize) {
            self.cx.push(from.cx[k]);
            self.cy.push(from.cy[k]);
            self.fx.push(from.fx[k]);
            self.fy.push(from.fy[k]);
            self.acc.push(from.acc[k]);
        }
    }

    fn clear(&mut self) {
        self.cx.clear();
        self.cy.clear();
        self.fx.clear();
        self.fy.clear();
        self.acc.clear();
    }
}

/// Per-thread scratch of `eval_many`, reused between calls.
#[derive(Default)]
struct Scratch {
    keys: BatchKeys,
    chunk: Batch,
    /// The points of the chunk that search ring `r`, and their indices in the chunk.
    sub: Batch,
    at: Vec<u32>,
    offsets: Vec<[i32; 2]>,
    lanes: Lanes,
}

thread_local!(static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default()));

/// What the batch kernel needs of the noise.
#[derive(Debug, Clone, Copy)]
struct BatchParams {
    seed: u32,
    exp_neg_mean: Option<f32>,
    count: u32,
    metric: WorleyMetric,
    /// Whether the level is AVX-512 (`wide::nearest`).
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    wide: bool,
}

impl WorleyNoise {
    /// [`Noise2::eval_many`] with its kernels compiled for `level`: the 3x3 cells of every point
    /// of a chunk, then ring `r = 2..=R` for those points whose least distance may still
    /// shrink (`worley_search`), gathered into whole groups of lanes.
    fn eval_many_at<A: Address2>(&self, level: crate::simd::Level, addr: &A, p: &Points, out: &mut [f32]) {
        if self.output != WorleyOutput::F1 {
            for (k, o) in out.iter_mut().enumerate() {
                *o = self.eval(addr, [p.cx[k], p.cy[k]], [p.fx[k], p.fy[k]]);
            }
            return;
        }
        let wide = cfg!(target_arch = "x86_64") && level == crate::simd::Level::Avx512;
        let params = BatchParams {
            seed: self.seed,
            exp_neg_mean: self.exp_neg_mean,
            count: self.count,
            metric: self.metric,
            wide,
        };
        let squared = self.metric == WorleyMetric::Euclidean;
        SCRATCH.with_borrow_mut(|s| {
            for (c, out) in out.chunks_mut(CHUNK).enumerate() {
                let r = c * CHUNK..c * CHUNK + out.len();
                // Pad to whole groups with copies of the last point.
                let len = out.len().div_ceil(LANES) * LANES;
                fn pad<T: Copy>(v: &mut Vec<T>, src: &[T], len: usize) {
                    v.clear();
                    v.extend_from_slice(src);
                    v.resize(len, src[src.len() - 1]);
                }
                let b = &mut s.chunk;
                pad(&mut b.cx, &p.cx[r.clone()], len);
                pad(&mut b.cy, &p.cy[r.clone()], len);
                pad(&mut b.fx, &p.fx[r.clone()], len);
                pad(&mut b.fy, &p.fy[r], len);
                b.acc.clear();
                b.acc.resize(len, f32::INFINITY);
                // Fixed counts on Wang tiles: the kernel makes each lane's key from its point's
                // tile-relative form as it hashes it, so no key arrays are written and read again.
                let (lanes, acc) = (&mut s.lanes, &mut b.acc);
                let tiled = !A::IDENTITY
                    && params.exp_neg_mean.is_none()
                    && addr.with_tiles(&b.cx, &b.cy, &OFFSETS, |t| {
                        let keys = Keys { x: &[], y: &[], relative: false, tiles: Some(t) };
                        f1_points(level, keys, &OFFSETS, &b.fx, &b.fy, params, lanes, acc)
                    });
                if !tiled {
                    let keys = lane_keys(addr, &b.cx, &b.cy, &OFFSETS, &mut s.keys);
                    f1_points(level, keys, &OFFSETS, &b.fx, &b.fy, params, &mut s.lanes, &mut b.acc);
                }
                for ring_r in 2..=self.reach {
                    let b = &s.chunk;
                    // Mostly no point needs the ring: a fold that vectorizes says so before the
                    // list is built with a branch a point.
                    let need = |k: usize| may_improve(b.acc[k], ring_gap(ring_r, b.fx[k], b.fy[k]), squared);
                    let (acc, fx, fy) = (&b.acc[..out.len()], &b.fx[..out.len()], &b.fy[..out.len()]);
                    let any = acc
                        .iter()
                        .zip(fx)
                        .zip(fy)
                        .fold(false, |any, ((&a, &x), &y)| any | may_improve(a, ring_gap(ring_r, x, y), squared));
                    if !any {
                        break;
                    }
                    s.at.clear();
                    s.at.extend((0..out.len() as u32).filter(|&k| need(k as usize)));
                    s.sub.gather(&s.chunk, &s.at);
                    s.offsets.clear();
                    s.offsets.extend(ring(ring_r as i32).map(|(di, dj)| [di, dj]));
                    let sub = &mut s.sub;
                    let keys = lane_keys(addr, &sub.cx, &sub.cy, &s.offsets, &mut s.keys);
                    f1_points(level, keys, &s.offsets, &sub.fx, &sub.fy, params, &mut s.lanes, &mut sub.acc);
                    for (i, &k) in s.at.iter().enumerate() {
                        s.chunk.acc[k as usize] = sub.acc[i];
                    }
                }
                let clamp = self.reach as f32;
                for (o, &a) in out.iter_mut().zip(&s.chunk.acc) {
                    *o = if squared { a.sqrt() } else { a }.min(clamp);
                }
            }
        })
    }

    /// F1 over runs of pixels that share a cell: each neighbour point is compared against the
    /// whole run at once (a loop that vectorizes), with the same offsets as `eval`
    /// (`(fx - di) - px`). Euclidean keeps the least squared distance and takes one square root:
    /// `sqrt` is monotonic and correctly rounded, so `sqrt(min d^2) == min sqrt(d^2)` exactly.
    /// After the 3x3 cells, ring `r` is searched for the whole run while any of its pixels may
    /// still find a nearer point (more cells than `eval` visits, never a different minimum).
    fn fill_f1(&self, block: &CellBlock<Feature>, cols: &[(i32, f32)], grid: &Grid, y: i64, out: &mut [f32]) {
        let mut runs: Vec<(i32, usize, usize)> = Vec::new();
        for (i, &(cx, _)) in cols.iter().enumerate() {
            match runs.last_mut() {
                Some(run) if run.0 == cx => run.2 = i + 1,
                _ => runs.push((cx, i, i + 1)),
            }
        }
        // fx - di for di = -1, 0, 1, per column; other di per run, when a ring needs them.
        let shifted: [Vec<f32>; 3] = [-1.0f32, 0.0, 1.0].map(|d| cols.iter().map(|&(_, fx)| fx - d).collect());
        let fxs: Vec<f32> = cols.iter().map(|&(_, fx)| fx).collect();
        let sides: Vec<f32> = fxs.iter().map(|&x| x.min(1.0 - x)).collect();
        let mut far = Vec::new();
        let squared = self.metric == WorleyMetric::Euclidean;
        let clamp = self.reach as f32;
        let level = crate::simd::level();
        let mut best = vec![0.0f32; grid.width];
        for (r, row) in out.chunks_mut(grid.width).enumerate() {
            let (cy, fy) = split_pixel(y + r as i64, grid.cell);
            for &(cx, start, end) in &runs {
                let acc = &mut best[start..end];
                acc.fill(f32::INFINITY);
                for (di, dj) in NEIGHBOURS {
                    let xs = &shifted[(di + 1) as usize][start..end];
                    let yd = fy - dj as f32;
                    for f in block.cell(cx + di, cy + dj) {
                        min_distance_run(level, acc, xs, f.x, yd - f.y, self.metric);
                    }
                }
                let (fx, side_y) = (&fxs[start..end], fy.min(1.0 - fy));
                for ring_r in 2..=self.reach {
                    // Without short-circuit, so that it vectorizes.
                    let need = acc.iter().zip(&sides[start..end]).fold(false, |need, (&a, &side_x)| {
                        need | may_improve(a, ring_gap_sides(ring_r, side_x, side_y), squared)
                    });
                    if !need {
                        break;
                    }
                    for (di, dj) in ring(ring_r as i32) {
                        let cell = block.cell(cx + di, cy + dj);
                        if cell.is_empty() {
                            continue;
                        }
                        far.clear();
                        far.extend(fx.iter().map(|&x| x - di as f32));
                        let yd = fy - dj as f32;
                        for f in cell {
                            min_distance_run(level, acc, &far, f.x, yd - f.y, self.metric);
                        }
                    }
                }
                for (o, &m) in row[start..end].iter_mut().zip(acc.iter()) {
                    *o = if squared { m.sqrt() } else { m }.min(clamp);
                }
            }
        }
    }
}

/// `acc[i] = min(acc[i], d(xs[i] - px, dy))`, squared for Euclidean.
#[inline(always)]
fn min_distance_run_kernel(acc: &mut [f32], xs: &[f32], px: f32, dy: f32, metric: WorleyMetric) {
    match metric {
        WorleyMetric::Euclidean => {
            let dy2 = dy * dy;
            for (a, &x) in acc.iter_mut().zip(xs) {
                let dx = x - px;
                *a = a.min(dx * dx + dy2);
            }
        }
        WorleyMetric::Manhattan => {
            let ady = dy.abs();
            for (a, &x) in acc.iter_mut().zip(xs) {
                *a = a.min((x - px).abs() + ady);
            }
        }
        WorleyMetric::Chebyshev => {
            let ady = dy.abs();
            for (a, &x) in acc.iter_mut().zip(xs) {
                *a = a.min((x - px).abs().max(ady));
            }
        }
    }
}

/// `st[k]`: the generator's first state for the cell of key `(kx[k], ky[k]) + d`.
#[inline(always)]
fn hash_keys(kx: &[i32], ky: &[i32], d: [i32; 2], seed: u32, st: &mut [u32]) {
    let n = st.len();
    let (kx, ky) = (&kx[..n], &ky[..n]);
    for k in 0..n {
        st[k] = pcg3d([kx[k].wrapping_add(d[0]) as u32, ky[k].wrapping_add(d[1]) as u32, seed])[0];
    }
}

/// [`hash_keys`] of the keys at offset `d` from the points of a tile batch
/// ([`tile_relative_key`]), made in the same loop.
#[inline(always)]
fn hash_tile_keys(t: TileBatch<'_>, d: [i32; 2], seed: u32, st: &mut [u32]) {
    let n = st.len();
    let (lx, ly, packed) = (&t.lx[..n], &t.ly[..n], &t.packed[..n]);
    for k in 0..n {
        let [x, y] = tile_relative_key(lx[k], ly[k], packed[k], d, t.band);
        st[k] = pcg3d([x as u32, y as u32, seed])[0];
    }
}

/// [`hash_keys`] of the cells `(cx[k], cy[k]) + offsets[o]` into `st[o * n + k]`, a group of
/// points at a time: `pcg3d`'s first products are linear in the key (`(c + d) a` is
/// `c a + d a`, and so is the first `y z`, `z` being the seed's), so each point's part is
/// multiplied once for its 9 offsets and each lane does 3 multiplies instead of 6. The same
/// values, mod 2^32.
#[inline(always)]
fn hash_offsets(cx: &[i32], cy: &[i32], offsets: &[[i32; 2]], seed: u32, st: &mut [u32]) {
    const A: u32 = 1664525;
    const C: u32 = 1013904223;
    let n = cx.len();
    let z = seed.wrapping_mul(A).wrapping_add(C);
    for pg in 0..n / LANES {
        let (gx, gy) = (&cx[pg * LANES..(pg + 1) * LANES], &cy[pg * LANES..(pg + 1) * LANES]);
        let xa: [u32; LANES] = std::array::from_fn(|l| (gx[l] as u32).wrapping_mul(A).wrapping_add(C));
        let ya: [u32; LANES] = std::array::from_fn(|l| (gy[l] as u32).wrapping_mul(A).wrapping_add(C));
        let yz: [u32; LANES] = std::array::from_fn(|l| ya[l].wrapping_mul(z));
        for (o, d) in offsets.iter().enumerate() {
            let (dx, dy) = ((d[0] as u32).wrapping_mul(A), (d[1] as u32).wrapping_mul(A));
            let dyz = dy.wrapping_mul(z);
            let out = &mut st[o * n + pg * LANES..o * n + (pg + 1) * LANES];
            for l in 0..LANES {
                let x = xa[l].wrapping_add(dx).wrapping_add(yz[l].wrapping_add(dyz));
                let y = ya[l].wrapping_add(dy).wrapping_add(z.wrapping_mul(x));
                let w = z.wrapping_add(x.wrapping_mul(y));
                let (x, y, w) = (x ^ x >> 16, y ^ y >> 16, w ^ w >> 16);
                out[l] = x.wrapping_add(y.wrapping_mul(w));
            }
        }
    }
}

/// Each lane's count and state from the cache as it is (one gather), and whether its key was
/// there.
#[inline(always)]
fn probe_counts(
    t: &[u64; SLOTS],
    kx: &[i32],
    ky: &[i32],
    d: [i32; 2],
    hit: &mut [u32],
    count: &mut [u32],
    state: &mut [u32],
) {
    let n = hit.len();
    let (kx, ky, count, state) = (&kx[..n], &ky[..n], &mut count[..n], &mut state[..n]);
    for i in 0..n {
        let (k, tag) = slot(kx[i].wrapping_add(d[0]), ky[i].wrapping_add(d[1]));
        let e = t[k];
        hit[i] = (e as u32 & TAG_MASK == tag) as u32;
        (count[i], state[i]) = (e as u32 >> TAG_BITS, (e >> 32) as u32);
    }
}

/// The cell keys of the batch kernel's lanes: every lane's (`relative` false; lane `o * n + k`
/// at `o * n + k`), or each point's cell, to which the kernel adds the lane's offset (identity
/// addressing: no key arrays written and read again), or, for fixed counts on Wang tiles, each
/// point's tile-relative form, from which the kernel makes each lane's key as it hashes it
/// (`tiles`; `x` and `y` then empty).
#[derive(Debug, Clone, Copy)]
struct Keys<'a> {
    x: &'a [i32],
    y: &'a [i32],
    relative: bool,
    tiles: Option<TileBatch<'a>>,
}

impl<'a> Keys<'a> {
    /// The keys of offset `o`'s `n` lanes as points' keys and what to add to them.
    #[inline(always)]
    fn of_offset(self, o: usize, n: usize, offsets: &[[i32; 2]]) -> (&'a [i32], &'a [i32], [i32; 2]) {
        if self.relative {
            (&self.x[..n], &self.y[..n], offsets[o])
        } else {
            (&self.x[o * n..(o + 1) * n], &self.y[o * n..(o + 1) * n], [0, 0])
        }
    }
}

/// Lanes of a group in the batch kernel: cells whose generators run in lockstep.
const LANES: usize = 16;

/// Per-lane and per-group state of the batch kernel, reused.
#[derive(Debug, Default)]
struct Lanes {
    state: Vec<u32>,
    product: Vec<f32>,
    count: Vec<u32>,
    /// Largest count of each group.
    most: Vec<u32>,
    active: Vec<u32>,
    next: Vec<u32>,
    /// The lanes whose cell was not in `counts`, and their counts computed.
    miss: Missed,
    /// Whether each lane's cell was in `counts`.
    hit: Vec<u32>,
    /// The compacted lanes of `wide::nearest`.
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    tail: Tail,
    counts: CountCache,
}

/// Lanes whose cell missed the count cache, compacted: lane index, then as [`Lanes`].
#[derive(Debug, Default)]
struct Missed {
    lane: Vec<u32>,
    state: Vec<u32>,
    product: Vec<f32>,
    count: Vec<u32>,
}

/// Lanes compacted by `wide::nearest`: state, count, point, offsets.
#[derive(Debug, Default)]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
struct Tail {
    state: Vec<u32>,
    count: Vec<u32>,
    point: Vec<u32>,
    x: Vec<f32>,
    y: Vec<f32>,
}

/// Slots of [`CountCache`]: a 64 x 64 window of keys, 32 KiB.
const SLOTS: usize = 4096;

/// Bits of an entry's tag ([`slot`]); the count (at most 1024) takes the next 11.
const TAG_BITS: u32 = 21;
const TAG_MASK: u32 = (1 << TAG_BITS) - 1;

/// The tag of an empty slot, which no key has ([`slot`]).
const NO_TAG: u32 = 1 << 20;

/// Batches that skip [`CountCache`] after one that missed in most of its lanes: sparse points
/// share few cells, and there the probe and the stores cost more than the hits save.
const SKIP_AFTER_MISSES: u32 = 15;

/// Poisson counts by cell key, per thread: each slot holds a key's tag, its cell's count and
/// its generator's state after the count (one u64, one gather), in the slot of the key's low 6
/// bits along each axis. Points of a batch, and of the batches after it, mostly share cells,
/// and a hit skips the cell's hash and its Poisson rounds (each group of lanes runs as many as
/// its largest count). An entry is a pure function of its key, so a stale slot is only a miss.
#[derive(Debug, Default)]
struct CountCache {
    /// The noise the entries are for: seed and threshold bits.
    owner: Option<(u32, u32)>,
    /// Tag, count << 21 and state << 32.
    entries: Vec<u64>,
    /// Batches left to skip the cache, plus 1 ([`SKIP_AFTER_MISSES`]).
    skip: u32,
}

impl CountCache {
    /// Whether a batch of the noise of `seed` and threshold `g` uses the cache (emptied first
    /// if it held another noise's counts).
    fn begin(&mut self, seed: u32, g: f32) -> bool {
        if self.owner != Some((seed, g.to_bits())) {
            self.entries.clear();
            self.entries.resize(SLOTS, NO_TAG as u64);
            self.owner = Some((seed, g.to_bits()));
            self.skip = 0;
        }
        self.skip = self.skip.saturating_sub(1);
        self.skip == 0
    }

    /// The slots, for the noise of the last [`CountCache::begin`].
    fn slots(&mut self) -> &mut [u64; SLOTS] {
        (&mut self.entries[..]).try_into().unwrap()
    }
}

/// The slot of a key in [`CountCache`] and its tag there: the rest of each axis, 10 bits, for
/// keys within `±2^15` cells (a slot and a tag then name one key); for others a tag that is
/// never stored (nor [`NO_TAG`]), as they are not.
#[inline(always)]
fn slot(kx: i32, ky: i32) -> (usize, u32) {
    let (hx, hy) = (kx >> 6, ky >> 6);
    let near = ((hx + (1 << 9)) as u32 | (hy + (1 << 9)) as u32) < 1 << 10;
    let tag = (hx as u32 & 0x3ff) | (hy as u32 & 0x3ff) << 10;
    ((kx as u32 as usize & 63) | (ky as u32 as usize & 63) << 6, if near { tag } else { NO_TAG + 1 })
}

#[inline(always)]
fn group<T>(v: &mut [T], g: usize) -> &mut [T; LANES] {
    (&mut v[g * LANES..(g + 1) * LANES]).try_into().unwrap()
}

/// Each lane's Poisson count and its generator's state after the count, for the cell
/// `key(i)` of lane `i` (`state.len()` lanes, whole groups): the cell's hash, then rounds of
/// draws in groups of [`LANES`], each group for as many rounds as its largest count, and a
/// group goes on only while one of its lanes does (the multiplied uniforms still above `g`,
/// `e^-mean`), at most 1024 points a cell.
#[inline(always)]
fn poisson_counts(
    key: impl Fn(usize) -> (i32, i32),
    seed: u32,
    g: f32,
    state: &mut [u32],
    product: &mut [f32],
    count: &mut [u32],
    [active, next]: [&mut Vec<u32>; 2],
) {
    active.clear();
    for gi in 0..state.len() / LANES {
        let key: [(i32, i32); LANES] = std::array::from_fn(|l| key(gi * LANES + l));
        let (st, pr, ct) = (group(state, gi), group(product, gi), group(count, gi));
        let mut any = false;
        for l in 0..LANES {
            let s1 = lcg(pcg3d([key[l].0 as u32, key[l].1 as u32, seed])[0]);
            st[l] = s1;
            pr[l] = unit24(rxs_m_xs(s1));
            ct[l] = 0;
            any |= pr[l] > g;
        }
        if any {
            active.push(gi as u32);
        }
    }
    while !active.is_empty() {
        // Branch-free appends: whether a group goes on is data, not a branch to mispredict.
        next.resize(active.len(), 0);
        let mut len = 0;
        for &gi in active.iter() {
            let (st, pr, ct) = (group(state, gi as usize), group(product, gi as usize), group(count, gi as usize));
            let mut any = false;
            for l in 0..LANES {
                let go = (pr[l] > g) & (ct[l] < 1024);
                let s1 = lcg(st[l]);
                let t = pr[l] * unit24(rxs_m_xs(s1));
                st[l] = if go { s1 } else { st[l] };
                pr[l] = if go { t } else { pr[l] };
                ct[l] += go as u32;
                any |= (pr[l] > g) & (ct[l] < 1024);
            }
            next[len] = gi;
            len += any as usize;
        }
        next.truncate(len);
        std::mem::swap(active, next);
    }
}

/// The least distance of every point `k` (offsets `fx, fy`) to the feature points of its
/// cells at `offsets` (the cell at `offsets[o]` keyed at `o * n + k`; `n` a whole number of
/// groups of [`LANES`]) folded into `acc[k]`, with `eval`'s arithmetic. Lane `o * n + k` is
/// the cell at offset `o` of point `k`; groups of [`LANES`] lanes run their cell generators in
/// lockstep: each round of Knuth's Poisson loop takes one more draw in the lanes whose product
/// is still above the threshold (the others keep their state), and visits only the groups with
/// such lanes, so the work follows each group's largest count, not the batch's, and the groups
/// of a round are independent (no chain of latencies). Then feature point `m` of every cell of
/// the groups that have one is compared at once, masked where a cell has fewer points. The
/// least distance is squared for Euclidean (`sqrt` is monotonic and correctly rounded, so its
/// root is `eval`'s least distance exactly).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn f1_points_kernel(
    keys: Keys<'_>,
    offsets: &[[i32; 2]],
    fx: &[f32],
    fy: &[f32],
    p: BatchParams,
    s: &mut Lanes,
    acc: &mut [f32],
) {
    let n = fx.len();
    let total = offsets.len() * n;
    let keys_len = match (keys.tiles, keys.relative) {
        (Some(_), _) => 0,
        (None, true) => n,
        (None, false) => total,
    };
    assert!(n % LANES == 0 && fy.len() == n && acc.len() == n && keys.x.len() >= keys_len && keys.y.len() >= keys_len);
    // Tile-relative keys serve fixed counts only (the Poisson path reads key arrays).
    assert!(keys.tiles.is_none() || p.exp_neg_mean.is_none(), "tile-relative keys with a Poisson count");
    let groups = total / LANES;
    s.state.resize(total, 0);
    s.product.resize(total, 0.0);
    s.count.resize(total, 0);
    s.most.resize(groups, 0);
    s.hit.resize(total, 0);
    let state = &mut s.state[..total];
    // The key of lane `l` of group `gi`.
    let group_key = |gi: usize, l: usize| {
        let (o, k) = (gi * LANES / n, gi * LANES % n + l);
        let (xs, ys, d) = keys.of_offset(o, n, offsets);
        (xs[k].wrapping_add(d[0]), ys[k].wrapping_add(d[1]))
    };
    match p.exp_neg_mean {
        None => {
            if let Some(t) = keys.tiles {
                for (o, &d) in offsets.iter().enumerate() {
                    hash_tile_keys(t, d, p.seed, &mut state[o * n..(o + 1) * n]);
                }
            } else if keys.relative {
                hash_offsets(&keys.x[..n], &keys.y[..n], offsets, p.seed, state);
            } else {
                for o in 0..offsets.len() {
                    let (xs, ys, d) = keys.of_offset(o, n, offsets);
                    hash_keys(xs, ys, d, p.seed, &mut state[o * n..(o + 1) * n]);
                }
            }
            s.count.fill(p.count);
            s.most.fill(p.count);
        }
        Some(g) => {
            let lane_key = |i: usize| group_key(i / LANES, i % LANES);
            let cached = s.counts.begin(p.seed, g);
            if cached {
                let t = s.counts.slots();
                for o in 0..offsets.len() {
                    let (xs, ys, d) = keys.of_offset(o, n, offsets);
                    let r = o * n..(o + 1) * n;
                    probe_counts(t, xs, ys, d, &mut s.hit[r.clone()], &mut s.count[r.clone()], &mut state[r]);
                }
                // The lanes that missed, compacted (branch-free appends) and padded to whole
                // groups with copies of the last: only they run the hash and the Poisson rounds,
                // so a few misses (keys that share a slot) no longer cost their whole groups.
                let hit = &mut s.hit[..total];
                // Room for every lane and a group of padding; kept, not cleared, between batches.
                let m = &mut s.miss;
                if m.lane.len() < total + LANES {
                    m.lane.resize(total + LANES, 0);
                }
                let mut missed = 0;
                for gi in 0..groups {
                    // Most groups hit in every lane: one test each.
                    if group(hit, gi).iter().fold(1, |a, &h| a & h) == 1 {
                        continue;
                    }
                    for (l, &h) in group(hit, gi).iter().enumerate() {
                        m.lane[missed] = (gi * LANES + l) as u32;
                        missed += (h == 0) as usize;
                    }
                }
                let padded = missed.div_ceil(LANES) * LANES;
                if missed > 0 {
                    let last = m.lane[missed - 1];
                    m.lane[missed..padded].fill(last);
                }
                if m.state.len() < padded {
                    m.state.resize(padded, 0);
                    m.count.resize(padded, 0);
                    m.product.resize(padded, 0.0);
                }
                let lanes = &m.lane[..padded];
                poisson_counts(
                    |i| lane_key(lanes[i] as usize),
                    p.seed,
                    g,
                    &mut m.state[..padded],
                    &mut m.product[..padded],
                    &mut m.count[..padded],
                    [&mut s.active, &mut s.next],
                );
                let (count, t) = (&mut s.count[..total], s.counts.slots());
                for j in 0..missed {
                    let i = m.lane[j] as usize;
                    (state[i], count[i]) = (m.state[j], m.count[j]);
                    let (x, y) = lane_key(i);
                    let (k, tag) = slot(x, y);
                    // Far keys are not stored: their tag would name a near key's slot.
                    if tag < NO_TAG {
                        t[k] = (tag | count[i] << TAG_BITS) as u64 | (state[i] as u64) << 32;
                    }
                }
                if missed * 2 > total {
                    s.counts.skip = SKIP_AFTER_MISSES + 1;
                }
            } else {
                poisson_counts(
                    lane_key,
                    p.seed,
                    g,
                    state,
                    &mut s.product[..total],
                    &mut s.count[..total],
                    [&mut s.active, &mut s.next],
                );
            }
            let count = &mut s.count[..total];
            for gi in 0..groups {
                s.most[gi] = group(count, gi).iter().fold(0, |m, &c| m.max(c));
            }
        }
    }
    #[cfg(target_arch = "x86_64")]
    if p.wide {
        // SAFETY: `wide` only where `simd::detect` found AVX-512.
        return unsafe {
            match p.metric {
                WorleyMetric::Euclidean => wide::nearest::<0>(s, n, offsets, fx, fy, acc),
                WorleyMetric::Manhattan => wide::nearest::<1>(s, n, offsets, fx, fy, acc),
                WorleyMetric::Chebyshev => wide::nearest::<2>(s, n, offsets, fx, fy, acc),
            }
        };
    }
    match p.metric {
        WorleyMetric::Euclidean => nearest::<0>(s, n, offsets, fx, fy, acc),
        WorleyMetric::Manhattan => nearest::<1>(s, n, offsets, fx, fy, acc),
        WorleyMetric::Chebyshev => nearest::<2>(s, n, offsets, fx, fy, acc),
    }
}

/// [`nearest`] on AVX-512 with the long counts' lanes compacted (`vpcompressd`).
#[cfg(target_arch = "x86_64")]
mod wide {
    use super::{group, Lanes, JUMP, LANES};
    use std::arch::x86_64::*;

    /// Rounds every group runs in place; its lanes with more points go on compacted.
    const HEAD: u32 = 2;

    /// Point `m` of each lane's cell (from the state after the count `st`) against the
    /// lane's point at `x0, y0` (offsets already taken), folded into `best` where `m < ct`;
    /// [`super::nearest`]'s arithmetic.
    #[inline]
    #[target_feature(enable = "avx512f")]
    fn step<const METRIC: u8>(m: u32, st: __m512i, ct: __m512i, x0: __m512, y0: __m512, best: __m512) -> __m512 {
        let (j0, j1) = (JUMP[2 * m as usize + 1], JUMP[2 * m as usize + 2]);
        let sx =
            _mm512_add_epi32(_mm512_mullo_epi32(st, _mm512_set1_epi32(j0[0] as i32)), _mm512_set1_epi32(j0[1] as i32));
        let sy =
            _mm512_add_epi32(_mm512_mullo_epi32(st, _mm512_set1_epi32(j1[0] as i32)), _mm512_set1_epi32(j1[1] as i32));
        let dx = _mm512_sub_ps(x0, unit24(rxs_m_xs(sx)));
        let dy = _mm512_sub_ps(y0, unit24(rxs_m_xs(sy)));
        let d = match METRIC {
            0 => _mm512_add_ps(_mm512_mul_ps(dx, dx), _mm512_mul_ps(dy, dy)),
            1 => _mm512_add_ps(_mm512_abs_ps(dx), _mm512_abs_ps(dy)),
            _ => _mm512_max_ps(_mm512_abs_ps(dx), _mm512_abs_ps(dy)),
        };
        let keep = _mm512_cmpgt_epu32_mask(ct, _mm512_set1_epi32(m as i32)) & _mm512_cmp_ps_mask::<_CMP_LT_OQ>(d, best);
        _mm512_mask_mov_ps(best, keep, d)
    }

    #[inline]
    #[target_feature(enable = "avx512f")]
    fn rxs_m_xs(s: __m512i) -> __m512i {
        let sh = _mm512_add_epi32(_mm512_srli_epi32::<28>(s), _mm512_set1_epi32(4));
        let w = _mm512_mullo_epi32(_mm512_xor_si512(_mm512_srlv_epi32(s, sh), s), _mm512_set1_epi32(277803737));
        _mm512_xor_si512(_mm512_srli_epi32::<22>(w), w)
    }

    #[inline]
    #[target_feature(enable = "avx512f")]
    fn unit24(w: __m512i) -> __m512 {
        _mm512_mul_ps(_mm512_cvtepi32_ps(_mm512_srli_epi32::<8>(w)), _mm512_set1_ps(1.0 / 16777216.0))
    }

    /// [`super::nearest`]: each group runs [`HEAD`] rounds (or fewer, its largest count); its
    /// lanes with more points are compacted, per offset (so each point is in a tail at most
    /// once: the tail's least distances go back by a gather and a scatter without conflicts),
    /// and the tail runs its remaining rounds in whole groups, so a round of a few long counts
    /// no longer costs a round of every lane of their groups. `min` is exact in any order.
    #[target_feature(enable = "avx512f,avx2")]
    pub(super) fn nearest<const METRIC: u8>(
        s: &mut Lanes,
        n: usize,
        offsets: &[[i32; 2]],
        fx: &[f32],
        fy: &[f32],
        acc: &mut [f32],
    ) {
        let (fx, fy, acc) = (&fx[..n], &fy[..n], &mut acc[..n]);
        let point_groups = n / LANES;
        for v in [&mut s.tail.state, &mut s.tail.count, &mut s.tail.point] {
            v.resize(n, 0);
        }
        for v in [&mut s.tail.x, &mut s.tail.y] {
            v.resize(n, 0.0);
        }
        let iota = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        for (o, off) in offsets.iter().enumerate() {
            let (ox, oy) = (_mm512_set1_ps(off[0] as f32), _mm512_set1_ps(off[1] as f32));
            let mut len = 0;
            for pg in 0..point_groups {
                let gi = o * point_groups + pg;
                let most = s.most[gi];
                if most == 0 {
                    continue;
                }
                let r = pg * LANES..(pg + 1) * LANES;
                // SAFETY: whole groups of 16 lanes (`group` checks the bounds), and the tails
                // hold `n` lanes, of which one offset fills at most `n`.
                unsafe {
                    let st = _mm512_loadu_si512(group(&mut s.state, gi).as_ptr() as *const _);
                    let ct = _mm512_loadu_si512(group(&mut s.count, gi).as_ptr() as *const _);
                    // `eval`'s offsets: (frac - o) - feature.
                    let x0 = _mm512_sub_ps(_mm512_loadu_ps(fx[r.clone()].as_ptr()), ox);
                    let y0 = _mm512_sub_ps(_mm512_loadu_ps(fy[r.clone()].as_ptr()), oy);
                    let a = group(acc, pg).as_mut_ptr();
                    let mut best = _mm512_loadu_ps(a);
                    for m in 0..most.min(HEAD) {
                        best = step::<METRIC>(m, st, ct, x0, y0, best);
                    }
                    _mm512_storeu_ps(a, best);
                    if most > HEAD {
                        let more = _mm512_cmpgt_epu32_mask(ct, _mm512_set1_epi32(HEAD as i32));
                        let k = _mm512_add_epi32(iota, _mm512_set1_epi32((pg * LANES) as i32));
                        _mm512_mask_compressstoreu_epi32(s.tail.state[len..].as_mut_ptr() as *mut _, more, st);
                        _mm512_mask_compressstoreu_epi32(s.tail.count[len..].as_mut_ptr() as *mut _, more, ct);
                        _mm512_mask_compressstoreu_epi32(s.tail.point[len..].as_mut_ptr() as *mut _, more, k);
                        _mm512_mask_compressstoreu_ps(s.tail.x[len..].as_mut_ptr() as *mut _, more, x0);
                        _mm512_mask_compressstoreu_ps(s.tail.y[len..].as_mut_ptr() as *mut _, more, y0);
                        len += more.count_ones() as usize;
                    }
                }
            }
            for t in (0..len).step_by(LANES) {
                let live: __mmask16 = if len - t >= LANES { 0xffff } else { (1 << (len - t)) - 1 };
                // SAFETY: masked loads and stores within the tails' `len` lanes; the points'
                // indices are below `n`.
                unsafe {
                    let st = _mm512_maskz_loadu_epi32(live, s.tail.state[t..].as_ptr() as *const _);
                    let ct = _mm512_maskz_loadu_epi32(live, s.tail.count[t..].as_ptr() as *const _);
                    let k = _mm512_maskz_loadu_epi32(live, s.tail.point[t..].as_ptr() as *const _);
                    let x0 = _mm512_maskz_loadu_ps(live, s.tail.x[t..].as_ptr());
                    let y0 = _mm512_maskz_loadu_ps(live, s.tail.y[t..].as_ptr());
                    let mut best = _mm512_mask_i32gather_ps::<4>(_mm512_setzero_ps(), live, k, acc.as_ptr());
                    let most = _mm512_reduce_max_epu32(ct);
                    for m in HEAD..most {
                        best = step::<METRIC>(m, st, ct, x0, y0, best);
                    }
                    _mm512_mask_i32scatter_ps::<4>(acc.as_mut_ptr(), live, k, best);
                }
            }
        }
    }
}

/// The generator `j` steps on: state `s` becomes `JUMP[j][0] * s + JUMP[j][1]` (an LCG step is
/// affine mod 2^32), for `j` up to the `2 * 1024 + 2` steps of a cell's last feature point.
static JUMP: [[u32; 2]; 2 * 1024 + 3] = {
    let mut t = [[1u32, 0]; 2 * 1024 + 3];
    let mut j = 1;
    while j < t.len() {
        t[j] = [t[j - 1][0].wrapping_mul(747796405), lcg(t[j - 1][1])];
        j += 1;
    }
    t
};

/// Every lane's cell's feature points against the lane's point, `acc = min(acc, d)` (`METRIC`
/// 0: squared Euclidean, 1: Manhattan, 2: Chebyshev), masked beyond each count: a group at a
/// time, its lanes in registers for all of its `m` below the group's largest count. Point `m`
/// comes from the state after the count by a jump of `2m + 1` and `2m + 2` steps, so the
/// points of a group do not wait on each other (the chain of LCG steps was 2 multiplies a
/// point). `min` is exact in any order, so the order of the cells and points is free.
#[inline(always)]
fn nearest<const METRIC: u8>(s: &mut Lanes, n: usize, offsets: &[[i32; 2]], fx: &[f32], fy: &[f32], acc: &mut [f32]) {
    let (fx, fy, acc) = (&fx[..n], &fy[..n], &mut acc[..n]);
    let point_groups = n / LANES;
    for (o, off) in offsets.iter().enumerate() {
        let (ox, oy) = (off[0] as f32, off[1] as f32);
        for pg in 0..point_groups {
            let gi = o * point_groups + pg;
            let most = s.most[gi] as usize;
            if most == 0 {
                continue;
            }
            let (st, ct) = (*group(&mut s.state, gi), *group(&mut s.count, gi));
            let (gx, gy) = (&fx[pg * LANES..(pg + 1) * LANES], &fy[pg * LANES..(pg + 1) * LANES]);
            // `eval`'s offsets: (frac - o) - feature.
            let x0: [f32; LANES] = std::array::from_fn(|l| gx[l] - ox);
            let y0: [f32; LANES] = std::array::from_fn(|l| gy[l] - oy);
            let a = group(acc, pg);
            let mut best = *a;
            for (m, jump) in JUMP[1..2 * most + 1].chunks_exact(2).enumerate() {
                let ([mx, cx], [my, cy]) = (jump[0], jump[1]);
                for l in 0..LANES {
                    let sx = st[l].wrapping_mul(mx).wrapping_add(cx);
                    let sy = st[l].wrapping_mul(my).wrapping_add(cy);
                    let dx = x0[l] - unit24(rxs_m_xs(sx));
                    let dy = y0[l] - unit24(rxs_m_xs(sy));
                    let d = match METRIC {
                        0 => dx * dx + dy * dy,
                        1 => dx.abs() + dy.abs(),
                        _ => dx.abs().max(dy.abs()),
                    };
                    // `min` as a compare and select: neither is NaN, and a tie keeps equal bits
                    // (no distance is -0), so it is `f32::min` in one instruction, not three.
                    best[l] = if ((m as u32) < ct[l]) & (d < best[l]) { d } else { best[l] };
                }
            }
            *a = best;
        }
    }
}

crate::multiversion!(fn f1_points => f1_points_kernel(
    keys: Keys<'_>, offsets: &[[i32; 2]], fx: &[f32], fy: &[f32], p: BatchParams, s: &mut Lanes,
    acc: &mut [f32],
));

crate::multiversion!(fn min_distance_run => min_distance_run_kernel(
    acc: &mut [f32], xs: &[f32], px: f32, dy: f32, metric: WorleyMetric,
));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::address::Unbounded;
    use crate::hash::SplitMix64;

    const METRICS: [WorleyMetric; 3] = [WorleyMetric::Euclidean, WorleyMetric::Manhattan, WorleyMetric::Chebyshev];
    const DISTANCES: [WorleyOutput; 5] =
        [WorleyOutput::F1, WorleyOutput::F2, WorleyOutput::F3, WorleyOutput::F4, WorleyOutput::F2MinusF1];

    /// `min(F_n, R)` by brute force over every feature point within `R + 3` cells, in f64.
    fn brute_force(n: &WorleyNoise, c: [i32; 2], f: [f32; 2]) -> f64 {
        let reach = n.reach as i32 + 3;
        let mut d = Vec::new();
        let mut pts = Vec::new();
        for dj in -reach..=reach {
            for di in -reach..=reach {
                pts.clear();
                n.features([c[0] + di, c[1] + dj], &mut pts);
                for p in &pts {
                    let (x, y) = (f[0] as f64 - di as f64 - p.x as f64, f[1] as f64 - dj as f64 - p.y as f64);
                    d.push(match n.metric {
                        WorleyMetric::Euclidean => x.hypot(y),
                        WorleyMetric::Manhattan => x.abs() + y.abs(),
                        WorleyMetric::Chebyshev => x.abs().max(y.abs()),
                    });
                }
            }
        }
        d.sort_by(f64::total_cmp);
        let fk = |k: usize| d.get(k).copied().unwrap_or(f64::INFINITY).min(n.reach as f64);
        match n.output {
            WorleyOutput::F2MinusF1 => fk(1) - fk(0),
            o => fk(nth(o) - 1),
        }
    }

    /// The ring search equals `min(F_n, R)` over all feature points (to f32 rounding), for
    /// every metric and distance output, from sparse Poisson points to dense fixed counts.
    #[test]
    fn search_is_exact_up_to_the_reach() {
        let mut rng = SplitMix64::new(1);
        for metric in METRICS {
            for output in DISTANCES {
                for (points, poisson) in
                    [(0.05, true), (0.5, true), (2.0, true), (9.0, true), (1.0, false), (4.0, false)]
                {
                    let n = WorleyNoise::new(points, poisson, metric, output, 4).unwrap();
                    for _ in 0..150 {
                        let c = [rng.below(100) as i32 - 50, rng.below(100) as i32 - 50];
                        let f = [
                            rng.below(1 << 20) as f32 / (1 << 20) as f32,
                            rng.below(1 << 20) as f32 / (1 << 20) as f32,
                        ];
                        let (got, want) = (n.eval(&Unbounded, c, f) as f64, brute_force(&n, c, f));
                        assert!((got - want).abs() < 1e-5, "{metric:?} {output:?} {points} {poisson}: {got} vs {want}");
                    }
                }
            }
        }
    }

    #[test]
    fn poisson_and_fixed_counts() {
        let n = WorleyNoise::new(2.0, true, WorleyMetric::Euclidean, WorleyOutput::F1, 1).unwrap();
        let mut pts = Vec::new();
        for i in 0..20000 {
            n.features([i % 100, i / 100], &mut pts);
        }
        let mean = pts.len() as f64 / 20000.0;
        assert!((mean - 2.0).abs() < 0.05, "{mean}");
        let n = WorleyNoise::new(3.0, false, WorleyMetric::Euclidean, WorleyOutput::F1, 1).unwrap();
        pts.clear();
        n.features([7, -9], &mut pts);
        assert_eq!(pts.len(), 3);
        assert!(pts.iter().all(|p| (0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y)));
        assert!(WorleyNoise::new(2.5, false, WorleyMetric::Euclidean, WorleyOutput::F1, 1).is_err());
        assert!(WorleyNoise::new(0.0, true, WorleyMetric::Euclidean, WorleyOutput::F1, 1).is_err());
        let e = WorleyNoise::new(0.005, true, WorleyMetric::Euclidean, WorleyOutput::F1, 1).unwrap_err().to_string();
        assert!(e.contains("0.005") && e.contains("at least 0.01, at most 64"), "{e}");
    }

    /// Where no point lies within the reach, every distance is the reach and the id 0: one
    /// empty cell repeated (period 1) leaves the whole plane empty.
    #[test]
    fn empty_plane_gives_the_reach() {
        let period = crate::address::Periodic::new(1).unwrap();
        let empty = |seed| {
            let mut pts = Vec::new();
            WorleyNoise::new(0.05, true, WorleyMetric::Chebyshev, WorleyOutput::F1, seed)
                .unwrap()
                .features([0, 0], &mut pts);
            pts.is_empty()
        };
        let seed = (0..).find(|&s| empty(s)).unwrap();
        for output in DISTANCES.into_iter().chain([WorleyOutput::CellId]) {
            let n = WorleyNoise::new(0.05, true, WorleyMetric::Chebyshev, output, seed).unwrap();
            let want = match output {
                WorleyOutput::CellId | WorleyOutput::F2MinusF1 => 0.0,
                _ => n.reach as f32,
            };
            assert_eq!(n.eval(&period, [3, -2], [0.5, 0.25]), want, "{output:?}");
        }
    }

    /// The map fast paths equal the per-pixel path bit for bit, unbounded and on the plane.
    #[test]
    fn fast_paths_equal_per_pixel_for_every_metric() {
        use crate::address::{PlaneColors, Wang};
        use crate::noise::{fill_rows_per_pixel, Grid};
        use crate::tiling::{MappingSpec, TileMapping};
        fn check<A: Address2>(n: &WorleyNoise, a: &A) {
            let grid = Grid { x0: -45, y0: 0, width: 197, cell: 5 };
            let (mut want, mut got) = (vec![0.0; 197 * 20], vec![0.0; 197 * 20]);
            fill_rows_per_pixel(n, a, &grid, -7, &mut want);
            n.fill_rows(a, &grid, -7, &mut got);
            assert!(want == got, "{n:?}");
        }
        let m = TileMapping::new(&MappingSpec::Pcg, 2, 4).unwrap();
        for metric in METRICS {
            for output in [WorleyOutput::F1, WorleyOutput::F2, WorleyOutput::CellId] {
                for (points, poisson) in [(0.05, true), (0.3, true), (2.0, true), (3.0, false)] {
                    let n = WorleyNoise::new(points, poisson, metric, output, 4).unwrap();
                    check(&n, &Unbounded);
                    check(&n, &Wang::new(PlaneColors::new(m.clone()), 2 * n.reach, n.reach, n.reach()).unwrap());
                }
            }
        }
    }

    /// `eval_many` equals `eval` bit for bit at every SIMD level: every metric and output,
    /// Poisson and fixed counts, unbounded and on the Wang plane and map.
    #[test]
    fn eval_many_equals_eval_at_every_level() {
        use crate::address::{MapColors, PlaneColors, Wang};
        use crate::tiling::{MappingSpec, TileMapping, WeiLayout};
        let mut rng = SplitMix64::new(8);
        let n = 600;
        let xs: Vec<f64> =
            (0..n).map(|k| (rng.below(1 << 20) as f64 - 5e5) / if k % 3 == 0 { 1.0 } else { 64.0 }).collect();
        let ys: Vec<f64> =
            (0..n).map(|k| (rng.below(1 << 20) as f64 - 5e5) / if k % 5 == 0 { 2.0 } else { 32.0 }).collect();
        let mut p = Points::default();
        p.split(&xs, &ys, 1.0);
        let m = TileMapping::new(&MappingSpec::Pcg, 3, 4).unwrap();
        fn check<A: Address2>(noise: &WorleyNoise, a: &A, p: &Points) {
            for level in crate::simd::available() {
                let mut got = vec![0.0; p.len()];
                noise.eval_many_at(level, a, p, &mut got);
                for k in 0..p.len() {
                    let want = noise.eval(a, [p.cx[k], p.cy[k]], [p.fx[k], p.fy[k]]);
                    assert_eq!(got[k].to_bits(), want.to_bits(), "{noise:?} {level:?} point {k}");
                }
            }
        }
        for metric in [WorleyMetric::Euclidean, WorleyMetric::Manhattan, WorleyMetric::Chebyshev] {
            for output in [WorleyOutput::F1, WorleyOutput::F2, WorleyOutput::F2MinusF1, WorleyOutput::CellId] {
                for (points, poisson) in [(0.05, true), (2.0, true), (9.0, true), (1.0, false), (3.0, false)] {
                    let noise = WorleyNoise::new(points, poisson, metric, output, 5).unwrap();
                    // The smallest tiles the reach allows, and a band one wider than it.
                    let (r, reach) = (noise.reach, noise.reach());
                    let plane = Wang::new(PlaneColors::new(m.clone()), 2 * r + 1, r, reach).unwrap();
                    let map = Wang::new(MapColors::new(WeiLayout::new(2).unwrap()), 2 * r + 2, r + 1, reach).unwrap();
                    check(&noise, &Unbounded, &p);
                    check(&noise, &plane, &p);
                    check(&noise, &map, &p);
                }
            }
        }
    }

    /// `eval_many` equals `eval` where the count cache hits: points dense in a few cells,
    /// evaluated twice, with noises of other seeds and means between (each resets the cache),
    /// keys 64 cells apart (one slot) and keys the cache does not hold, at every SIMD level.
    #[test]
    fn eval_many_equals_eval_through_the_count_cache() {
        use crate::address::{PlaneColors, Wang};
        use crate::tiling::{MappingSpec, TileMapping};
        let mut rng = SplitMix64::new(9);
        let n = 700;
        // Some 64 cells off (the same slots), some past the keys the cache holds (2^15), two
        // sets of those in the same slots too.
        let shift = |k: usize| [0.0, 0.0, 0.0, 0.0, 64.0, 3e6, 3e6 + 64.0, -2.5e6][k % 8];
        let xs: Vec<f64> = (0..n).map(|k| rng.below(1 << 16) as f64 / 4096.0 + shift(k)).collect();
        let ys: Vec<f64> = (0..n).map(|_| rng.below(1 << 16) as f64 / 4096.0 - 3.0).collect();
        let mut p = Points::default();
        p.split(&xs, &ys, 1.0);
        let m = TileMapping::new(&MappingSpec::Pcg, 2, 4).unwrap();
        fn check<A: Address2>(noise: &WorleyNoise, a: &A, p: &Points, level: crate::simd::Level) {
            let want: Vec<f32> = (0..p.len()).map(|k| noise.eval(a, [p.cx[k], p.cy[k]], [p.fx[k], p.fy[k]])).collect();
            let mut got = vec![0.0; p.len()];
            // Enough batches that the cache is probed again after a batch of misses, and fills.
            for _ in 0..2 * SKIP_AFTER_MISSES {
                noise.eval_many_at(level, a, p, &mut got);
                for k in 0..p.len() {
                    assert_eq!(got[k].to_bits(), want[k].to_bits(), "{noise:?} {level:?} point {k}");
                }
            }
        }
        for level in crate::simd::available() {
            for (points, seed) in [(2.0, 5), (2.0, 6), (0.5, 6), (9.0, 6), (2.0, 5)] {
                let noise = WorleyNoise::new(points, true, WorleyMetric::Euclidean, WorleyOutput::F1, seed).unwrap();
                let plane =
                    Wang::new(PlaneColors::new(m.clone()), 4 * noise.reach, noise.reach, noise.reach()).unwrap();
                check(&noise, &Unbounded, &p, level);
                check(&noise, &plane, &p, level);
            }
        }
    }

    /// `hash_offsets` is `pcg3d` of each key, wrapping keys included.
    #[test]
    fn hash_offsets_is_pcg3d() {
        let mut rng = SplitMix64::new(3);
        let mut cx: Vec<i32> = (0..32).map(|_| rng.next_u64() as i32).collect();
        let cy: Vec<i32> = (0..32).map(|_| rng.next_u64() as i32 >> (rng.below(32) as u32)).collect();
        (cx[0], cx[1]) = (i32::MAX, i32::MIN);
        let offsets = [[0, 0], [-1, 2], [3, -1], [-33, -33]];
        let mut st = vec![0; 4 * 32];
        hash_offsets(&cx, &cy, &offsets, 0x9e37_79b9, &mut st);
        for (o, d) in offsets.iter().enumerate() {
            for k in 0..32 {
                let key = [cx[k].wrapping_add(d[0]) as u32, cy[k].wrapping_add(d[1]) as u32, 0x9e37_79b9];
                assert_eq!(st[o * 32 + k], pcg3d(key)[0], "offset {d:?} point {k}");
            }
        }
    }

    /// The jump table steps the generator as `lcg` does.
    #[test]
    fn jumps_step_the_generator() {
        let s = 0x1234_5678u32;
        let mut t = s;
        for (j, &[a, c]) in JUMP.iter().enumerate() {
            assert_eq!(a.wrapping_mul(s).wrapping_add(c), t, "{j} steps");
            t = lcg(t);
        }
    }

    #[test]
    fn names_round_trip() {
        for &m in WorleyMetric::NAMES {
            assert!(WorleyMetric::by_name(m).is_ok());
        }
        for &o in WorleyOutput::NAMES {
            assert!(WorleyOutput::by_name(o).is_ok());
        }
        assert!(WorleyOutput::by_name("f5").is_err());
    }
}
