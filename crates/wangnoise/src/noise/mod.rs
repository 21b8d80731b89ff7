//! Noise functions, each written once and generic over the addressing.
//!
//! A noise is evaluated at a point given as the lattice cell (or grid cell) that contains it and
//! the offset inside that cell, in cell units: `cell = floor(x / w)`, `frac = x / w - cell` for
//! a pixel coordinate `x` and cell size `w`. Splitting the point keeps the offset exact far from
//! the origin, and makes a pixel of the plane and the same pixel of the map bit-identical.

pub mod better_gradient;
mod cell_block;
pub mod gabor;
pub mod gabor3;
pub mod perlin;
pub mod worley;
pub mod worley3;
pub mod worley_search;

use crate::address::{Address2, Address3, Reach};

pub use better_gradient::BetterGradientNoise;

/// 2D gradients of length `radius` at the evenly spread angles `(2k + 1) pi / n` (`n` =
/// `order.len()`), in the given order of `k`. Computed in f64 and rounded once, so the tables do
/// not depend on f32 libm details.
pub(crate) fn circle_gradients(order: Vec<u32>, radius: f64) -> Vec<[f32; 2]> {
    let n = order.len() as f64;
    order
        .into_iter()
        .map(|k| {
            let a = std::f64::consts::PI * (2 * k + 1) as f64 / n;
            [(radius * a.cos()) as f32, (radius * a.sin()) as f32]
        })
        .collect()
}
pub use gabor::{GaborConstants, GaborNoise, GaborParams};
pub use perlin::{GradientNoise, Gradients2, LatticeHash, PerlinTable, OLANO_MODULUS};
pub use worley::{WorleyConstants, WorleyMetric, WorleyNoise, WorleyOutput};
pub use worley3::WorleyNoise3;

/// A regular pixel grid: pixel `(px, py)` samples the noise at its centre.
#[derive(Debug, Clone, Copy)]
pub struct Grid {
    /// Plane pixel coordinates of the grid's first pixel.
    pub x0: i64,
    /// Plane pixel row of the grid's first row.
    pub y0: i64,
    /// Pixels per row.
    pub width: usize,
    /// Cell size in pixels.
    pub cell: u32,
}

/// Cell and in-cell offset of pixel `p`'s centre for cell size `w`.
#[inline]
pub fn split_pixel(p: i64, w: u32) -> (i32, f32) {
    let w64 = w as i64;
    let cell = p.div_euclid(w64);
    let m = p.rem_euclid(w64);
    (cell as i32, (m as f32 + 0.5) / w as f32)
}

/// Each pixel column of `grid`'s rows split as [`split_pixel`] does, bit for bit, but stepping
/// from the first column instead of dividing at each: each place in the cell is divided once.
pub(crate) fn row_columns(grid: &Grid) -> Vec<(i32, f32)> {
    let w = grid.cell as i64;
    let (mut cell, mut m) = (grid.x0.div_euclid(w), grid.x0.rem_euclid(w));
    let places = cell_places(grid.cell, grid.width);
    let mut cols = Vec::with_capacity(grid.width);
    for _ in 0..grid.width {
        let fx = if places.is_empty() { (m as f32 + 0.5) / grid.cell as f32 } else { places[m as usize] };
        cols.push((cell as i32, fx));
        m += 1;
        if m == w {
            (cell, m) = (cell + 1, 0);
        }
    }
    cols
}

/// The offset of every place in a cell of `cell` pixels, as [`split_pixel`] gives it, where a
/// row of `width` pixels covers a whole cell; empty where the cell is wider than the row (its
/// columns are then divided one by one).
pub(crate) fn cell_places(cell: u32, width: usize) -> Vec<f32> {
    if cell as usize > width {
        return Vec::new();
    }
    (0..cell).map(|m| (m as f32 + 0.5) / cell as f32).collect()
}

/// A row's runs of pixels in one cell, (first pixel, end, cell column): what [`cell_runs`] finds
/// in [`row_columns`], computed from the cell boundaries.
pub(crate) fn grid_runs(grid: &Grid) -> Vec<(usize, usize, i32)> {
    let w = grid.cell as i64;
    let (mut cell, m) = (grid.x0.div_euclid(w), grid.x0.rem_euclid(w));
    let mut runs = Vec::with_capacity(grid.width / grid.cell as usize + 2);
    let (mut start, mut len) = (0usize, (w - m) as usize);
    while start < grid.width {
        let end = (start + len).min(grid.width);
        runs.push((start, end, cell as i32));
        (start, cell, len) = (end, cell + 1, grid.cell as usize);
    }
    runs
}

/// A row's runs of pixels in one cell, from its pixels' [`split_pixel`]s: (first pixel, end,
/// cell column). The reference [`grid_runs`] is tested against.
#[cfg(test)]
fn cell_runs(cols: &[(i32, f32)]) -> Vec<(usize, usize, i32)> {
    let mut runs: Vec<(usize, usize, i32)> = Vec::new();
    for (c, &(cx, _)) in cols.iter().enumerate() {
        match runs.last_mut() {
            Some(run) if run.2 == cx => run.1 = c + 1,
            _ => runs.push((c, c + 1, cx)),
        }
    }
    runs
}

/// Cell and in-cell offset of coordinate `x` (in pixels) for cell size `w`.
#[inline]
pub fn split_coord(x: f64, w: f64) -> (i32, f32) {
    let u = x / w;
    let cell = u.floor();
    let mut f = (u - cell) as f32;
    if f >= 1.0 {
        // (u - cell) just below 1 can round up in f32; keep the offset inside the cell.
        f = 1.0 - f32::EPSILON / 2.0;
    }
    (cell as i32, f)
}

/// A 2D noise function.
pub trait Noise2: Sync + Send {
    /// How far the noise reads across a cell edge (lattice rows or cells), which sets the
    /// smallest Wang band.
    fn reach(&self) -> Reach;

    /// Value at offset `frac` inside cell `cell`.
    fn eval<A: Address2>(&self, addr: &A, cell: [i32; 2], frac: [f32; 2]) -> f32;

    /// Fill `out` (`rows = out.len() / grid.width` rows) for the grid's pixel rows starting at
    /// plane row `y`. The default evaluates every pixel; noises override it with a fast path that
    /// must give identical output (the "optimized" map path of the paper's §7.2).
    fn fill_rows<A: Address2>(&self, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
        fill_rows_per_pixel(self, addr, grid, y, out)
    }

    /// `out[k] = eval(addr, [p.cx[k], p.cy[k]], [p.fx[k], p.fy[k]])` for every point of the
    /// batch, bit for bit. Noises override it with code that evaluates many points at once.
    fn eval_many<A: Address2>(&self, addr: &A, p: &Points, out: &mut [f32]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.eval(addr, [p.cx[k], p.cy[k]], [p.fx[k], p.fy[k]]);
        }
    }

    /// [`Noise2::eval_many`] at plane coordinates ([`Coords`]): `out[k]` is the value at
    /// `(c.xs[k], c.ys[k])` ([`Points::split`], in `points`, then `eval_many`), and whether
    /// every coordinate is within `±c.limit`. Where one is not, `out` is unspecified. Noises
    /// override it to split, check and evaluate in one pass.
    fn eval_coords<A: Address2, C: Coordinate>(
        &self,
        addr: &A,
        c: Coords<C>,
        points: &mut Points,
        out: &mut [f32],
    ) -> bool {
        eval_coords_in_stages(self, addr, c, points, out)
    }

    /// Add this noise as one octave of a fractal sum to `out` ([`Octave`]); `scratch` is as long
    /// as `out`. Noises whose fast path can add in place override it to skip the scratch pass.
    fn add_octave_rows<A: Address2>(
        &self,
        addr: &A,
        grid: &Grid,
        y: i64,
        out: &mut [f32],
        scratch: &mut [f32],
        step: Octave,
    ) {
        self.fill_rows(addr, grid, y, scratch);
        accumulate_octave(crate::simd::level(), out, scratch, step);
    }
}

/// A batch of points as plane coordinates, for [`Noise2::eval_coords`].
#[derive(Debug)]
pub struct Coords<'a, C> {
    /// The x coordinates, in pixels.
    pub xs: &'a [C],
    /// The y coordinates, as many.
    pub ys: &'a [C],
    /// The cell size in pixels.
    pub cell: f64,
    /// The coordinate limit: the answer says whether every coordinate is within `±limit`
    /// ([`within_limit`]); an infinite limit checks nothing.
    pub limit: f64,
}

impl<C> Clone for Coords<'_, C> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<C> Copy for Coords<'_, C> {}

/// [`Noise2::eval_coords`] in stages: the split with the check in its pass, then `eval_many`;
/// nothing is evaluated where a coordinate is out of range.
pub fn eval_coords_in_stages<N: Noise2 + ?Sized, A: Address2, C: Coordinate>(
    noise: &N,
    addr: &A,
    c: Coords<C>,
    points: &mut Points,
    out: &mut [f32],
) -> bool {
    if !points.split_within(c.xs, c.ys, c.cell, c.limit) && c.limit != f64::INFINITY {
        return false;
    }
    noise.eval_many(addr, points, out);
    true
}

/// Whether coordinate `v` is within `±limit` (NaN is not).
#[inline(always)]
pub fn within_limit(v: f64, limit: f64) -> bool {
    v.abs() <= limit
}

/// A batch of points in split form ([`split_coord`]), structure of arrays.
#[derive(Debug, Default, Clone)]
pub struct Points {
    /// Cell column of each point.
    pub cx: Vec<i32>,
    /// Cell row of each point.
    pub cy: Vec<i32>,
    /// Offset inside the cell along x, in cell units, in `[0, 1)`.
    pub fx: Vec<f32>,
    /// Offset inside the cell along y, in cell units, in `[0, 1)`.
    pub fy: Vec<f32>,
}

impl Points {
    /// Split plane coordinates for cell size `w`, exactly as [`split_coord`] does (f32
    /// coordinates as their exact f64 values).
    pub fn split<C: Coordinate>(&mut self, xs: &[C], ys: &[C], w: f64) {
        self.split_within(xs, ys, w, f64::INFINITY);
    }

    /// [`Points::split`], and whether every coordinate is within `±limit` ([`within_limit`]),
    /// checked in the same pass.
    pub fn split_within<C: Coordinate>(&mut self, xs: &[C], ys: &[C], w: f64, limit: f64) -> bool {
        let n = xs.len();
        self.cx.resize(n, 0);
        self.cy.resize(n, 0);
        self.fx.resize(n, 0.0);
        self.fy.resize(n, 0.0);
        let level = crate::simd::level();
        C::split(level, xs, w, limit, &mut self.cx, &mut self.fx)
            & C::split(level, ys, w, limit, &mut self.cy, &mut self.fy)
    }

    /// The number of points.
    pub fn len(&self) -> usize {
        self.cx.len()
    }

    /// Whether the batch holds no point.
    pub fn is_empty(&self) -> bool {
        self.cx.is_empty()
    }
}

/// The float type of plane coordinates given in batches: f64, or f32 for half the memory
/// (an f32 converts to f64 exactly, so an f32 point has the value of the same point in f64).
pub trait Coordinate: Copy + Into<f64> + Send + Sync {
    /// [`split_coord`] of every coordinate of `v`, and whether each is within `±limit`
    /// ([`within_limit`]).
    fn split(level: crate::simd::Level, v: &[Self], w: f64, limit: f64, cell: &mut [i32], frac: &mut [f32]) -> bool;

    /// The slice as what it is, for kernels instantiated for each coordinate type.
    fn slice(v: &[Self]) -> Coordinates<'_>;
}

/// A slice of f64 or f32 coordinates ([`Coordinate::slice`]).
#[derive(Debug, Clone, Copy)]
pub enum Coordinates<'a> {
    /// f64 coordinates.
    F64(&'a [f64]),
    /// f32 coordinates.
    F32(&'a [f32]),
}

impl Coordinate for f64 {
    fn split(level: crate::simd::Level, v: &[f64], w: f64, limit: f64, cell: &mut [i32], frac: &mut [f32]) -> bool {
        let mut within = true;
        split_coords(level, v, w, limit, cell, frac, &mut within);
        within
    }
    fn slice(v: &[f64]) -> Coordinates<'_> {
        Coordinates::F64(v)
    }
}

impl Coordinate for f32 {
    fn split(level: crate::simd::Level, v: &[f32], w: f64, limit: f64, cell: &mut [i32], frac: &mut [f32]) -> bool {
        let mut within = true;
        split_coords_f32(level, v, w, limit, cell, frac, &mut within);
        within
    }
    fn slice(v: &[f32]) -> Coordinates<'_> {
        Coordinates::F32(v)
    }
}

/// [`split_coord`] for one cell size, in a form whose loops vectorize: the division by a power
/// of two as the multiplication by its exact inverse (the same result, much faster), chosen
/// once per loop ([`CoordSplit::exact`]), and the float-to-int conversion's saturation spelled out.
#[derive(Debug, Clone, Copy)]
pub(crate) struct CoordSplit {
    w: f64,
    inv: f64,
}

impl CoordSplit {
    pub(crate) fn new(w: f64) -> Self {
        CoordSplit { w, inv: 1.0 / w }
    }

    /// Whether the inverse is exact (`w` a power of two) and at most 1 (so that an f32 times
    /// it cannot overflow): callers instantiate their loop for each answer, so that `EXACT` is
    /// a constant inside it.
    #[inline(always)]
    pub(crate) fn exact(self) -> bool {
        self.inv * self.w == 1.0 && (self.w.to_bits() & ((1u64 << 52) - 1)) == 0 && self.w >= 1.0
    }

    /// [`split_coord`] of `x`, bit for bit; `EXACT` as [`CoordSplit::exact`] says.
    #[inline(always)]
    pub(crate) fn split<const EXACT: bool>(self, x: f64) -> (i32, f32) {
        let u = if EXACT { x * self.inv } else { x / self.w };
        let c = u.floor();
        let f = (u - c) as f32;
        let f = if f >= 1.0 { 1.0 - f32::EPSILON / 2.0 } else { f };
        // `as i32` semantics: NaN to 0, out of range to the nearest bound.
        let clamped = if c.is_nan() { 0.0 } else { c.clamp(i32::MIN as f64, i32::MAX as f64) };
        // SAFETY: `clamped` is an integer-valued f64 within i32's range.
        (unsafe { clamped.to_int_unchecked::<i32>() }, f)
    }

    /// [`CoordSplit::split`] of an f32 `x` in f32 arithmetic, bit for bit, where the inverse is
    /// exact ([`CoordSplit::exact`]): `x / w` is then exact in f32 but where it underflows, and
    /// so are its floor and, for `u >= 0` or `u <= -1`, `u - floor(u)`; for `-1 < u < 0`,
    /// `1 + u` rounded once to f32 equals it rounded to f64 then f32 (where the f64 sum is
    /// inexact, `|u| < 2^-29`, both round to 1, far from a tie, and take the clamp). A negative
    /// `u` that underflows to -0 takes the f64 answer (cell -1, the clamp) explicitly.
    #[inline(always)]
    pub(crate) fn split_f32(self, x: f32) -> (i32, f32) {
        const TOP: f32 = 2147483648.0; // 2^31
        let u = x * self.inv as f32;
        let c = u.floor();
        let f = u - c;
        let under = x < 0.0 && u == 0.0;
        let f = if f >= 1.0 || under { 1.0 - f32::EPSILON / 2.0 } else { f };
        // `as i32` semantics: NaN to 0, out of range to the nearest bound (the choice below;
        // NaN is replaced first, as the conversion may not see it).
        let finite = if c.is_nan() { 0.0 } else { c };
        // SAFETY: the operand is an integer-valued f32 within [-2^31, 2^31).
        let t = unsafe { finite.clamp(-TOP, 2147483520.0).to_int_unchecked::<i32>() };
        let cell = if c.is_nan() {
            0
        } else if c >= TOP {
            i32::MAX
        } else if under {
            -1
        } else {
            t
        };
        (cell, f)
    }
}

/// A coordinate type as the split kernels read it: the check and the split, in f32 arithmetic
/// for f32 where that is exact.
pub(crate) trait Lane: Coordinate {
    /// The limit as this type compares it.
    type Limit: Copy;
    /// `limit` for [`Lane::within`]: for f32, the largest f32 not above it (so the comparison
    /// is exact).
    fn limit(limit: f64) -> Self::Limit;
    /// [`within_limit`].
    fn within(self, limit: Self::Limit) -> bool;
    /// [`CoordSplit::split`] of the coordinate.
    fn split_lane<const EXACT: bool>(self, s: CoordSplit) -> (i32, f32);
}

impl Lane for f64 {
    type Limit = f64;
    fn limit(limit: f64) -> f64 {
        limit
    }
    #[inline(always)]
    fn within(self, limit: f64) -> bool {
        within_limit(self, limit)
    }
    #[inline(always)]
    fn split_lane<const EXACT: bool>(self, s: CoordSplit) -> (i32, f32) {
        s.split::<EXACT>(self)
    }
}

impl Lane for f32 {
    type Limit = f32;
    fn limit(limit: f64) -> f32 {
        let l = limit as f32;
        if l as f64 > limit {
            f32::from_bits(l.to_bits() - 1)
        } else {
            l
        }
    }
    #[inline(always)]
    fn within(self, limit: f32) -> bool {
        self.abs() <= limit
    }
    #[inline(always)]
    fn split_lane<const EXACT: bool>(self, s: CoordSplit) -> (i32, f32) {
        if EXACT {
            s.split_f32(self)
        } else {
            s.split::<false>(self as f64)
        }
    }
}

/// [`split_coord`] over many coordinates ([`CoordSplit`]), and the check against `±limit`.
#[inline(always)]
fn split_coords_kernel<C: Lane>(v: &[C], w: f64, limit: f64, cell: &mut [i32], frac: &mut [f32], within: &mut bool) {
    #[inline(always)]
    fn run<C: Lane, const EXACT: bool>(s: CoordSplit, v: &[C], limit: f64, cell: &mut [i32], frac: &mut [f32]) -> bool {
        let n = v.len();
        let (cell, frac) = (&mut cell[..n], &mut frac[..n]);
        let (mut ok, limit) = (true, C::limit(limit));
        for k in 0..n {
            ok &= v[k].within(limit);
            (cell[k], frac[k]) = v[k].split_lane::<EXACT>(s);
        }
        ok
    }
    let s = CoordSplit::new(w);
    *within =
        if s.exact() { run::<C, true>(s, v, limit, cell, frac) } else { run::<C, false>(s, v, limit, cell, frac) };
}

// Floor needs SSE4.1 to be an instruction: the baseline build calls libm per coordinate.
crate::multiversion!(fn split_coords => split_coords_kernel(
    v: &[f64], w: f64, limit: f64, cell: &mut [i32], frac: &mut [f32], within: &mut bool,
));
crate::multiversion!(fn split_coords_f32 => split_coords_kernel(
    v: &[f32], w: f64, limit: f64, cell: &mut [i32], frac: &mut [f32], within: &mut bool,
));

/// How one octave enters a fractal sum: `out = (prev + amp * shape(v)) [* norm]`, the operations
/// of `Field::sample`, in its order.
#[derive(Debug, Clone, Copy)]
pub struct Octave {
    /// The octave's amplitude, `gain^o`.
    pub amp: f32,
    /// Turbulence: the octave's absolute value.
    pub abs: bool,
    /// The first octave starts the sum from 0.
    pub first: bool,
    /// The last octave multiplies the sum by the normalisation.
    pub norm: Option<f32>,
}

impl Octave {
    /// The sum after this octave, from the sum before it (`prev`) and the octave's value `v`.
    #[inline(always)]
    pub fn apply(self, prev: f32, v: f32) -> f32 {
        let shaped = if self.abs { v.abs() } else { v };
        let sum = if self.first { 0.0 } else { prev } + self.amp * shaped;
        match self.norm {
            Some(n) => sum * n,
            None => sum,
        }
    }
}

#[inline(always)]
fn accumulate_octave_kernel(out: &mut [f32], octave: &[f32], step: Octave) {
    for (o, &v) in out.iter_mut().zip(octave) {
        *o = step.apply(*o, v);
    }
}

crate::multiversion!(pub(crate) fn accumulate_octave => accumulate_octave_kernel(out: &mut [f32], octave: &[f32], step: Octave));

/// The "default" path: the addressing applied at every lattice lookup of every pixel.
pub fn fill_rows_per_pixel<N: Noise2 + ?Sized, A: Address2>(noise: &N, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
    for (r, row) in out.chunks_mut(grid.width).enumerate() {
        let (cy, fy) = split_pixel(y + r as i64, grid.cell);
        for (c, v) in row.iter_mut().enumerate() {
            let (cx, fx) = split_pixel(grid.x0 + c as i64, grid.cell);
            *v = noise.eval(addr, [cx, cy], [fx, fy]);
        }
    }
}

/// A 3D noise function (solid noise).
pub trait Noise3: Sync + Send {
    /// Value at offset `frac` inside lattice cell `cell`.
    fn eval3<A: Address3>(&self, addr: &A, cell: [i32; 3], frac: [f32; 3]) -> f32;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_columns_equal_split_pixel() {
        for (x0, width, cell) in [
            (0, 100, 16),
            (-37, 90, 8),
            (5, 3, 100),
            (-1, 1, 1),
            (1 << 40, 70, 33),
            (32, 64, 32),
            (-5, 33, 32),
            (7, 32, 32),
        ] {
            let grid = Grid { x0, y0: 0, width, cell };
            let cols = row_columns(&grid);
            assert_eq!(cols.len(), width);
            for (c, &(cx, fx)) in cols.iter().enumerate() {
                let (wx, wf) = split_pixel(x0 + c as i64, cell);
                assert_eq!((cx, fx.to_bits()), (wx, wf.to_bits()), "x0 {x0} cell {cell} column {c}");
            }
            assert_eq!(grid_runs(&grid), cell_runs(&cols), "x0 {x0} width {width} cell {cell}");
        }
    }

    /// An f32 coordinate is within a limit exactly when its f64 value is.
    #[test]
    fn f32_limits_compare_as_f64() {
        for limit in [0.0, 1.0, 1000.3, 2f64.powi(35), 3.4e38, 3.5e38, 1e300, f64::INFINITY] {
            let l = <f32 as Lane>::limit(limit);
            let near = |x: f32| [x, f32::from_bits(x.to_bits().wrapping_sub(1)), f32::from_bits(x.to_bits() + 1)];
            for x in near(limit as f32).into_iter().chain(near(1000.25)).chain([
                0.0,
                -0.0,
                f32::NAN,
                f32::INFINITY,
                f32::MAX,
            ]) {
                for x in [x, -x] {
                    assert_eq!(x.within(l), within_limit(x as f64, limit), "{x} within {limit}");
                }
            }
        }
    }

    #[test]
    fn split_coords_equals_split_coord_at_every_simd_level() {
        let mut rng = crate::hash::SplitMix64::new(1);
        let mut v: Vec<f64> = vec![
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e300,
            -1e300,
            3e10,
            -3e10,
            -1e-300,
            -(2f64.powi(-60)),
            31.999999999999996,
            // f32 subnormals, and below half the least (-0 in f32), of both signs.
            -1e-45,
            1e-45,
            -3e-45,
            -1e-40,
            2e-39,
            -1e-38,
            -1e-46,
            // Cells at and past i32's range for small cells.
            2147483648.0,
            -2147483648.0,
            -2147483904.0,
            68719476736.0,
            -68719476736.0,
        ];
        v.extend((0..3000).map(|_| (rng.next_u64() as i64 as f64) / 2f64.powi(rng.below(60) as i32)));
        for w in [1.0, 3.0, 4.0, 16.0, 32.0, 100.0, 1024.0, 0.5] {
            for level in crate::simd::available() {
                let (mut cell, mut frac, mut within) = (vec![0; v.len()], vec![0.0; v.len()], true);
                split_coords(level, &v, w, f64::INFINITY, &mut cell, &mut frac, &mut within);
                assert!(!within, "NaN is not within");
                split_coords(level, &v[3..], w, 1e300, &mut cell[3..], &mut frac[3..], &mut within);
                assert!(!within, "infinities are not within");
                split_coords(level, &v[5..], w, 1e300, &mut cell[5..], &mut frac[5..], &mut within);
                assert!(within, "1e300 is");
                split_coords(level, &v[5..], w, 0.99e300, &mut cell[5..], &mut frac[5..], &mut within);
                assert!(!within, "1e300 is not within 0.99e300");
                split_coords(level, &v, w, f64::INFINITY, &mut cell, &mut frac, &mut within);
                for k in 0..v.len() {
                    let (c, f) = split_coord(v[k], w);
                    assert_eq!((cell[k], frac[k].to_bits()), (c, f.to_bits()), "{level:?} w={w} x={}", v[k]);
                }
                // f32 coordinates split as their f64 values.
                let v32: Vec<f32> = v.iter().map(|&x| x as f32).collect();
                split_coords_f32(level, &v32, w, f64::INFINITY, &mut cell, &mut frac, &mut within);
                for k in 0..v.len() {
                    let (c, f) = split_coord(v32[k] as f64, w);
                    assert_eq!((cell[k], frac[k].to_bits()), (c, f.to_bits()), "f32 {level:?} w={w} x={}", v32[k]);
                }
            }
        }
    }
}
