//! Worley's cellular texture basis (Worley 1996): feature points scattered over a grid of
//! cells, and `F_n`, the distance to the `n`-th nearest one.
//!
//! Each cell holds a Poisson number of points of a given mean (Knuth's product method) or a
//! fixed count, uniformly placed in the cell. A cell's points come from a small generator
//! (an LCG step with PCG's RXS-M-XS output, Jarzynski & Olano 2020) seeded with
//! `pcg3d(key.x, key.y, seed)`, so they follow the cell's *key* and Wang addressing applies
//! unchanged (`Reach::Cells { cells: 1 }`, the paper's §3.3).
//!
//! Distances are in cell units. The search covers the standard 3x3 cells around the point:
//! with low densities the true `F_n` can lie outside it (a point two cells away can be
//! nearer than every point found), and where fewer than `n` points are found `F_n` is the
//! largest distance the search region can hold (`2 sqrt 2`, 4 or 2 by metric), which keeps
//! `F1 <= F2 <= F3 <= F4`. The cell id output is a hash of the nearest point's cell key and
//! index within the cell, as a value in `[0, 1)` (0 where no point is found).

use super::gabor::{CellBlock, NEIGHBOURS};
use super::{split_pixel, Grid, Noise2, Points};
use crate::address::{Address2, BatchKeys, Reach};
use crate::error::{Error, Result};
use crate::hash::{pcg2d, pcg3d};
use serde::{Deserialize, Serialize};

/// Distance between a point and a feature point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WorleyMetric {
    Euclidean,
    Manhattan,
    Chebyshev,
}

/// What the noise returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WorleyOutput {
    F1,
    F2,
    F3,
    F4,
    #[serde(rename = "f2-f1")]
    F2MinusF1,
    CellId,
}

impl WorleyMetric {
    pub const NAMES: &'static [&'static str] = &["euclidean", "manhattan", "chebyshev"];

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

    /// The largest distance from a point of the centre cell to one in the 3x3 region.
    pub fn search_limit(self) -> f32 {
        match self {
            WorleyMetric::Euclidean => 8f32.sqrt(),
            WorleyMetric::Manhattan => 4.0,
            WorleyMetric::Chebyshev => 2.0,
        }
    }
}

impl WorleyOutput {
    pub const NAMES: &'static [&'static str] = &["f1", "f2", "f3", "f4", "f2-f1", "cell-id"];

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
/// and are capped by the search limit (where missing `F_n` sit).
pub fn nominal_range(output: WorleyOutput, metric: WorleyMetric, points: f64) -> (f32, f32) {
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
    let s = (2.0 / points.max(1e-3)).sqrt() as f32;
    (0.0, (base * m * s).min(metric.search_limit()))
}

/// Largest mean or fixed number of points per cell.
pub const MAX_POINTS: f64 = 64.0;

/// One feature point in its cell's units, with its id.
#[derive(Debug, Clone, Copy)]
pub(super) struct Feature {
    x: f32,
    y: f32,
    id: f32,
}

/// The point generator: LCG state, PCG RXS-M-XS output.
struct Pcg(u32);

/// The generator's state step.
#[inline(always)]
fn lcg(s: u32) -> u32 {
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

impl Pcg {
    #[inline]
    fn next(&mut self) -> u32 {
        self.0 = lcg(self.0);
        rxs_m_xs(self.0)
    }
    /// Uniform in `[0, 1)`, 24 bits, exact in f32.
    #[inline]
    fn uniform(&mut self) -> f32 {
        unit24(self.next())
    }
}

/// Worley noise on a grid of `cell`-pixel cells.
#[derive(Debug, Clone)]
pub struct WorleyNoise {
    /// Poisson threshold `exp(-mean)`, or `None` for a fixed count.
    exp_neg_mean: Option<f64>,
    count: u32,
    metric: WorleyMetric,
    output: WorleyOutput,
    seed: u32,
}

impl WorleyNoise {
    /// `points` per cell: the Poisson mean when `poisson`, else the exact count (whole).
    pub fn new(points: f64, poisson: bool, metric: WorleyMetric, output: WorleyOutput, seed: u32) -> Result<Self> {
        if !(points.is_finite() && points > 0.0 && points <= MAX_POINTS) {
            return Err(Error::invalid(
                "worley points per cell",
                points,
                format!("accepted: greater than 0, at most {MAX_POINTS}"),
            ));
        }
        if !poisson && points.fract() != 0.0 {
            return Err(Error::invalid(
                "worley points per cell",
                points,
                "a fixed count must be a whole number (or use a Poisson mean)",
            ));
        }
        Ok(WorleyNoise { exp_neg_mean: poisson.then(|| (-points).exp()), count: points as u32, metric, output, seed })
    }

    /// Appends the feature points of the cell with this key.
    #[inline]
    fn features(&self, key: [i32; 2], out: &mut Vec<Feature>) {
        let h = pcg3d([key[0] as u32, key[1] as u32, self.seed]);
        let mut rng = Pcg(h[0]);
        let n = match self.exp_neg_mean {
            None => self.count,
            Some(g) => {
                let mut n = 0;
                let mut t = rng.next() as f64 / 4294967296.0;
                while t > g && n < 1024 {
                    n += 1;
                    t *= rng.next() as f64 / 4294967296.0;
                }
                n
            }
        };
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
        Nearest { d: [self.metric.search_limit(); 4], id: 0.0 }
    }
}

/// The four smallest distances so far, ascending, and the nearest point's id.
struct Nearest {
    d: [f32; 4],
    id: f32,
}

impl Noise2 for WorleyNoise {
    fn reach(&self) -> Reach {
        Reach::Cells { cells: 1 }
    }

    fn eval<A: Address2>(&self, addr: &A, cell: [i32; 2], frac: [f32; 2]) -> f32 {
        let mut best = self.start();
        let mut pts = Vec::with_capacity(16);
        for (di, dj) in NEIGHBOURS {
            pts.clear();
            self.features(addr.key(cell[0] + di, cell[1] + dj), &mut pts);
            let (x, y) = (frac[0] - di as f32, frac[1] - dj as f32);
            for f in &pts {
                self.insert(&mut best, f, x, y);
            }
        }
        self.value(&best)
    }

    /// F1 (every metric): the 9 keys of every point from [`Address2::keys_around`], then lane
    /// loops over the points per neighbour cell (hash, Poisson count, feature points, least
    /// distance) that vectorize; other outputs evaluate per point. Identical to `eval`.
    fn eval_many<A: Address2>(&self, addr: &A, p: &Points, out: &mut [f32]) {
        self.eval_many_at(crate::simd::level(), addr, p, out)
    }

    /// Generates each cell's points once for the block (its cells and a ring of one), then
    /// searches them per pixel in the same order as `eval`: identical output.
    fn fill_rows<A: Address2>(&self, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
        let rows = out.len() / grid.width;
        if rows == 0 {
            return;
        }
        let block = CellBlock::for_rows(addr, grid, y, rows, 1, |key, v| self.features(key, v));
        let cols: Vec<(i32, f32)> = (0..grid.width).map(|c| split_pixel(grid.x0 + c as i64, grid.cell)).collect();
        if self.output == WorleyOutput::F1 {
            return self.fill_f1(&block, &cols, grid, y, out);
        }
        for (r, row) in out.chunks_mut(grid.width).enumerate() {
            let (cy, fy) = split_pixel(y + r as i64, grid.cell);
            for (o, &(cx, fx)) in row.iter_mut().zip(&cols) {
                let mut best = self.start();
                for (di, dj) in NEIGHBOURS {
                    let (x, y) = (fx - di as f32, fy - dj as f32);
                    for f in block.cell(cx + di, cy + dj) {
                        self.insert(&mut best, f, x, y);
                    }
                }
                *o = self.value(&best);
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

/// Points per pass of `eval_many` (its scratch stays in L1).
const CHUNK: usize = 256;

/// Per-thread scratch of `eval_many`, reused between calls.
#[derive(Default)]
struct Scratch {
    keys: BatchKeys,
    /// The chunk's points padded to whole groups of [`LANES`].
    cx: Vec<i32>,
    cy: Vec<i32>,
    fx: Vec<f32>,
    fy: Vec<f32>,
    out: Vec<f32>,
    lanes: Lanes,
}

thread_local!(static SCRATCH: std::cell::RefCell<Scratch> = std::cell::RefCell::new(Scratch::default()));

/// What the batch kernel needs of the noise.
#[derive(Debug, Clone, Copy)]
struct BatchParams {
    seed: u32,
    exp_neg_mean: Option<f64>,
    count: u32,
    metric: WorleyMetric,
    limit: f32,
}

impl WorleyNoise {
    /// [`Noise2::eval_many`] with its kernels compiled for `level`.
    fn eval_many_at<A: Address2>(&self, level: crate::simd::Level, addr: &A, p: &Points, out: &mut [f32]) {
        if self.output != WorleyOutput::F1 {
            for (k, o) in out.iter_mut().enumerate() {
                *o = self.eval(addr, [p.cx[k], p.cy[k]], [p.fx[k], p.fy[k]]);
            }
            return;
        }
        let params = BatchParams {
            seed: self.seed,
            exp_neg_mean: self.exp_neg_mean,
            count: self.count,
            metric: self.metric,
            limit: self.metric.search_limit(),
        };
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
                pad(&mut s.cx, &p.cx[r.clone()], len);
                pad(&mut s.cy, &p.cy[r.clone()], len);
                pad(&mut s.fx, &p.fx[r.clone()], len);
                pad(&mut s.fy, &p.fy[r], len);
                s.out.resize(len, 0.0);
                addr.keys_around(&s.cx, &s.cy, &OFFSETS, &mut s.keys);
                f1_points(level, &s.keys.x, &s.keys.y, &s.fx, &s.fy, params, &mut s.lanes, &mut s.out);
                out.copy_from_slice(&s.out[..out.len()]);
            }
        })
    }

    /// F1 over runs of pixels that share a cell: each neighbour point is compared against the
    /// whole run at once (a loop that vectorizes), with the same offsets as `eval`
    /// (`(fx - di) - px`). Euclidean keeps the least squared distance and takes one square root:
    /// `sqrt` is monotonic and correctly rounded, so `sqrt(min d^2) == min sqrt(d^2)` exactly.
    fn fill_f1(&self, block: &CellBlock<Feature>, cols: &[(i32, f32)], grid: &Grid, y: i64, out: &mut [f32]) {
        let mut runs: Vec<(i32, usize, usize)> = Vec::new();
        for (i, &(cx, _)) in cols.iter().enumerate() {
            match runs.last_mut() {
                Some(run) if run.0 == cx => run.2 = i + 1,
                _ => runs.push((cx, i, i + 1)),
            }
        }
        // fx - di for di = -1, 0, 1, per column.
        let shifted: [Vec<f32>; 3] = [-1.0f32, 0.0, 1.0].map(|d| cols.iter().map(|&(_, fx)| fx - d).collect());
        let limit = self.metric.search_limit();
        let level = crate::simd::level();
        let mut best = vec![0.0f32; grid.width];
        for (r, row) in out.chunks_mut(grid.width).enumerate() {
            let (cy, fy) = split_pixel(y + r as i64, grid.cell);
            for &(cx, start, end) in &runs {
                let acc = &mut best[start..end];
                acc.fill(f32::INFINITY);
                let mut any = false;
                for (di, dj) in NEIGHBOURS {
                    let xs = &shifted[(di + 1) as usize][start..end];
                    let yd = fy - dj as f32;
                    for f in block.cell(cx + di, cy + dj) {
                        any = true;
                        let dy = yd - f.y;
                        min_distance_run(level, acc, xs, f.x, dy, self.metric);
                    }
                }
                let o = &mut row[start..end];
                if !any {
                    o.fill(limit);
                    continue;
                }
                for (o, &m) in o.iter_mut().zip(acc.iter()) {
                    let d = if self.metric == WorleyMetric::Euclidean { m.sqrt() } else { m };
                    *o = d.min(limit);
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

/// Lanes of a group in the batch kernel: cells whose generators run in lockstep.
const LANES: usize = 16;

/// Per-lane and per-group state of the batch kernel, reused.
#[derive(Debug, Default)]
struct Lanes {
    state: Vec<u32>,
    product: Vec<f64>,
    count: Vec<u32>,
    /// Largest count of each group.
    most: Vec<u32>,
    active: Vec<u32>,
    next: Vec<u32>,
}

#[inline(always)]
fn group<T>(v: &mut [T], g: usize) -> &mut [T; LANES] {
    (&mut v[g * LANES..(g + 1) * LANES]).try_into().unwrap()
}

/// F1 of every point `k` (offsets `fx, fy`; neighbour `o`'s cell key at `o * n + k`; `n` a
/// whole number of groups of [`LANES`]), as `eval` computes it. Lane `o * n + k` is the cell
/// of neighbour `o` of point `k`; groups of [`LANES`] lanes run their cell generators in
/// lockstep: each round of Knuth's Poisson loop takes one more draw in the lanes whose product
/// is still above the threshold (the others keep their state), and visits only the groups with
/// such lanes, so the work follows each group's largest count, not the batch's, and the groups
/// of a round are independent (no chain of latencies). Then feature point `m` of every cell of
/// the groups that have one is compared at once, masked where a cell has fewer points. The
/// least distance (squared for Euclidean: `sqrt` is monotonic and correctly rounded) capped at
/// the search limit is `eval`'s `F1` exactly.
#[inline(always)]
fn f1_points_kernel(kx: &[i32], ky: &[i32], fx: &[f32], fy: &[f32], p: BatchParams, s: &mut Lanes, out: &mut [f32]) {
    let n = fx.len();
    assert!(n % LANES == 0 && fy.len() == n && out.len() == n && kx.len() >= 9 * n && ky.len() >= 9 * n);
    let (total, groups) = (9 * n, 9 * n / LANES);
    s.state.resize(total, 0);
    s.product.resize(total, 0.0);
    s.count.resize(total, 0);
    s.most.resize(groups, 0);
    let (kx, ky, state) = (&kx[..total], &ky[..total], &mut s.state[..total]);
    for i in 0..total {
        state[i] = pcg3d([kx[i] as u32, ky[i] as u32, p.seed])[0];
    }
    match p.exp_neg_mean {
        None => {
            s.count.fill(p.count);
            s.most.fill(p.count);
        }
        Some(g) => {
            let (product, count) = (&mut s.product[..total], &mut s.count[..total]);
            for i in 0..total {
                let st = lcg(state[i]);
                state[i] = st;
                product[i] = rxs_m_xs(st) as f64 / 4294967296.0;
                count[i] = 0;
            }
            s.active.clear();
            for gi in 0..groups {
                let pr = group(product, gi);
                if pr.iter().fold(false, |a, &t| a | (t > g)) {
                    s.active.push(gi as u32);
                }
            }
            while !s.active.is_empty() {
                // Branch-free appends: whether a group goes on is data, not a branch to mispredict.
                s.next.resize(s.active.len(), 0);
                let mut len = 0;
                for &gi in &s.active {
                    let (st, pr, ct) =
                        (group(state, gi as usize), group(product, gi as usize), group(count, gi as usize));
                    let mut any = false;
                    for l in 0..LANES {
                        let go = (pr[l] > g) & (ct[l] < 1024);
                        let s1 = lcg(st[l]);
                        let t = pr[l] * (rxs_m_xs(s1) as f64 / 4294967296.0);
                        st[l] = if go { s1 } else { st[l] };
                        pr[l] = if go { t } else { pr[l] };
                        ct[l] += go as u32;
                        any |= (pr[l] > g) & (ct[l] < 1024);
                    }
                    s.next[len] = gi;
                    len += any as usize;
                }
                s.next.truncate(len);
                std::mem::swap(&mut s.active, &mut s.next);
            }
            for gi in 0..groups {
                s.most[gi] = group(count, gi).iter().fold(0, |m, &c| m.max(c));
            }
        }
    }
    out.fill(f32::INFINITY);
    match p.metric {
        WorleyMetric::Euclidean => nearest::<0>(s, n, fx, fy, out),
        WorleyMetric::Manhattan => nearest::<1>(s, n, fx, fy, out),
        WorleyMetric::Chebyshev => nearest::<2>(s, n, fx, fy, out),
    }
    let euclidean = p.metric == WorleyMetric::Euclidean;
    for o in out.iter_mut() {
        let d = if euclidean { o.sqrt() } else { *o };
        *o = d.min(p.limit);
    }
}

/// Feature point `m` of every lane's cell against the lane's point, `acc = min(acc, d)`
/// (`METRIC` 0: squared Euclidean, 1: Manhattan, 2: Chebyshev), masked beyond each count, for
/// every `m` below the group's largest count.
#[inline(always)]
fn nearest<const METRIC: u8>(s: &mut Lanes, n: usize, fx: &[f32], fy: &[f32], acc: &mut [f32]) {
    let (fx, fy, acc) = (&fx[..n], &fy[..n], &mut acc[..n]);
    let point_groups = n / LANES;
    s.active.clear();
    s.active.extend((0..s.most.len() as u32).filter(|&gi| s.most[gi as usize] > 0));
    let mut m = 0;
    while !s.active.is_empty() {
        s.next.resize(s.active.len(), 0);
        let mut len = 0;
        for &gi in &s.active {
            let gi = gi as usize;
            let (o, pg) = (gi / point_groups, gi % point_groups);
            let (ox, oy) = (OFFSETS[o][0] as f32, OFFSETS[o][1] as f32);
            let (st, ct) = (group(&mut s.state, gi), group(&mut s.count, gi));
            let (gx, gy) = (&fx[pg * LANES..(pg + 1) * LANES], &fy[pg * LANES..(pg + 1) * LANES]);
            let a = group(acc, pg);
            for l in 0..LANES {
                let sx = lcg(st[l]);
                let sy = lcg(sx);
                st[l] = sy;
                // `eval`'s offsets: (frac - o) - feature.
                let dx = (gx[l] - ox) - unit24(rxs_m_xs(sx));
                let dy = (gy[l] - oy) - unit24(rxs_m_xs(sy));
                let d = match METRIC {
                    0 => dx * dx + dy * dy,
                    1 => dx.abs() + dy.abs(),
                    _ => dx.abs().max(dy.abs()),
                };
                let d = if m < ct[l] { d } else { f32::INFINITY };
                a[l] = a[l].min(d);
            }
            s.next[len] = gi as u32;
            len += (s.most[gi] > m + 1) as usize;
        }
        s.next.truncate(len);
        std::mem::swap(&mut s.active, &mut s.next);
        m += 1;
    }
}

crate::multiversion!(fn f1_points => f1_points_kernel(
    kx: &[i32], ky: &[i32], fx: &[f32], fy: &[f32], p: BatchParams, s: &mut Lanes, out: &mut [f32],
));

crate::multiversion!(fn min_distance_run => min_distance_run_kernel(
    acc: &mut [f32], xs: &[f32], px: f32, dy: f32, metric: WorleyMetric,
));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::address::Unbounded;
    use crate::hash::SplitMix64;

    /// F1 by brute force over a 7x7 region, against the 3x3 search at high density (where the
    /// nearest point is always within the 3x3 cells).
    #[test]
    fn f1_matches_brute_force_at_high_density() {
        for metric in [WorleyMetric::Euclidean, WorleyMetric::Manhattan, WorleyMetric::Chebyshev] {
            let n = WorleyNoise::new(8.0, true, metric, WorleyOutput::F1, 4).unwrap();
            let mut rng = SplitMix64::new(1);
            for _ in 0..2000 {
                let c = [rng.below(100) as i32 - 50, rng.below(100) as i32 - 50];
                let f = [rng.below(1 << 20) as f32 / (1 << 20) as f32, rng.below(1 << 20) as f32 / (1 << 20) as f32];
                let mut best = f32::INFINITY;
                let mut pts = Vec::new();
                for dj in -3..=3 {
                    for di in -3..=3 {
                        pts.clear();
                        n.features([c[0] + di, c[1] + dj], &mut pts);
                        for p in &pts {
                            let d = metric.dist(f[0] - di as f32 - p.x, f[1] - dj as f32 - p.y);
                            best = best.min(d);
                        }
                    }
                }
                assert_eq!(n.eval(&Unbounded, c, f), best, "{metric:?}");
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
    }

    #[test]
    fn empty_neighbourhood_gives_the_search_limit() {
        // A tiny density: almost every 3x3 region is empty.
        let n = WorleyNoise::new(0.001, true, WorleyMetric::Chebyshev, WorleyOutput::F4, 1).unwrap();
        assert_eq!(n.eval(&Unbounded, [0, 0], [0.5, 0.5]), 2.0);
        let id = WorleyNoise::new(0.001, true, WorleyMetric::Chebyshev, WorleyOutput::CellId, 1).unwrap();
        assert_eq!(id.eval(&Unbounded, [0, 0], [0.5, 0.5]), 0.0);
    }

    #[test]
    fn f1_fast_path_equals_per_pixel_for_every_metric() {
        use crate::noise::{fill_rows_per_pixel, Grid};
        for metric in [WorleyMetric::Euclidean, WorleyMetric::Manhattan, WorleyMetric::Chebyshev] {
            for (points, poisson) in [(0.3, true), (2.0, true), (3.0, false)] {
                let n = WorleyNoise::new(points, poisson, metric, WorleyOutput::F1, 4).unwrap();
                let grid = Grid { x0: -45, y0: 0, width: 197, cell: 11 };
                let (mut a, mut b) = (vec![0.0; 197 * 20], vec![0.0; 197 * 20]);
                fill_rows_per_pixel(&n, &Unbounded, &grid, -7, &mut a);
                n.fill_rows(&Unbounded, &grid, -7, &mut b);
                assert!(a == b, "{metric:?} {points} {poisson}");
            }
        }
    }

    /// `eval_many` equals `eval` bit for bit at every SIMD level: every metric and output,
    /// Poisson and fixed counts, unbounded and on the Wang plane and map.
    #[test]
    fn eval_many_equals_eval_at_every_level() {
        use crate::address::{MapColours, PlaneColours, Wang};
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
        let plane = Wang::new(PlaneColours::new(m), 7, 1, Reach::Cells { cells: 1 }).unwrap();
        let map = Wang::new(MapColours::new(WeiLayout::new(2).unwrap()), 6, 2, Reach::Cells { cells: 1 }).unwrap();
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
                    check(&noise, &Unbounded, &p);
                    check(&noise, &plane, &p);
                    check(&noise, &map, &p);
                }
            }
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
