//! Better gradient noise (Kensler, Knoll & Shirley 2008): gradient noise with Kensler's xor
//! hash `Px[x] ^ Py[y] (^ Pz[z])` over independent seeded permutations, and a radially
//! symmetric kernel of radius 2 summed over the 4x4 (4x4x4) nearest lattice points:
//! `value = sum w(t) (g . d)` with `d` the offset from the lattice point, `t = 1 - |d|^2 / 4`
//! and `w(t) = 4t^5 - 3t^4 = t^4 (4t - 3)` for `|d| < 2`, else 0.
//!
//! **The kernel.** Being a polynomial in `t`, i.e. in `r^2`, `w` is smooth at `r = 0`. It
//! must weigh 1 at the lattice point, `w(t = 1) = 4 - 3 = 1`, and meet zero smoothly at the
//! edge of its support, `r = 2` (`t = 0`): `dw/dr = w'(t) dt/dr = -(r/2) w'(t)`, so value and
//! first derivative vanish at `r = 2` exactly when `w(0) = w'(0) = 0`. `t^4 (4t - 3)` has a
//! fourfold root at `t = 0`, so its derivatives up to the third vanish there too (C3 at the
//! support's edge). It changes sign at `t = 3/4` (`r = 1`): the negative lobe for
//! `1 < r < 2` is what makes the kernel approximate the "global higher-order differencing
//! operator" of the report, removing energy above the lattice frequency.
//!
//! **Gradients.** 2D: 256 unit vectors at angles `2 pi (k + 1/2) / 256`; 3D: 256 unit vectors
//! on a Fibonacci sphere; both in a seeded order; the low 8 bits of the hash pick one. (The report's own table is a
//! set of random unit vectors; evenly spread ones serve the same purpose without a second
//! random table.) The 2D noise is a genuine 2D noise over 4x4 points, not a slice of the 3D
//! one. Values are scaled by [`SCALE2`] / [`SCALE3`] so that `|value| <= 1` holds as a hard
//! bound: with unit gradients `|g . d| <= |d|`, and `sum |w(r)| r` over the support is at
//! most 1.2042 in 2D and 1.9700 in 3D (maximised numerically over the cell).
//!
//! **Wang addressing.** On a tile edge line (`frac = 0` on that axis) the points at offset
//! `+-2` from the line sit at `r >= 2` and weigh 0, so the value there depends on the lattice
//! lines at offsets -1, 0 and +1: `Reach::Lattice { rows: 1 }`, band 1 at least. That is the
//! paper's "two rows instead of one" (§3.3): each tile holds two rows of edge-keyed lattice
//! points along each edge (the edge line itself and the row inside it along its west/north
//! edges, the last row inside and the shared line along its east/south edges), where Perlin
//! noise needs only the edge line.
//!
//! The permutation tables are sized like those of the Perlin family: a power of two covering
//! the addressing's key range (at least 256), so keys never alias.

use super::perlin::MAX_TABLE;
use super::{cell_places, grid_runs, row_columns, split_pixel, Grid, Noise2, Noise3, Points};
use crate::address::{Address2, Address3, BatchKeys, Reach};
use crate::error::{Error, Result};
use crate::hash::permutation;
use crate::simd::AlignedVec;

/// Scale of the 2D values: `1 / 1.2042`, rounded down (unscaled, 9 * 10^6 samples reach 1.115).
pub const SCALE2: f32 = 0.83;
/// Scale of the 3D values: `1 / 1.9700`, rounded down.
pub const SCALE3: f32 = 0.5;

/// The kernel weight at squared distance `d2` from a lattice point.
#[inline]
pub fn kernel(d2: f32) -> f32 {
    if d2 < 4.0 {
        let t = 1.0 - 0.25 * d2;
        let t2 = t * t;
        t2 * t2 * (4.0 * t - 3.0)
    } else {
        0.0
    }
}

/// Better gradient noise, 2D and 3D.
#[derive(Debug, Clone)]
pub struct BetterGradientNoise {
    px: Vec<u32>,
    py: Vec<u32>,
    pz: Vec<u32>,
    mask: u32,
    g2: Vec<[f32; 2]>,
    g3: Vec<[f32; 3]>,
}

impl BetterGradientNoise {
    /// `key_extent` is that of the addressing it will be used with.
    pub fn new(seed: u32, key_extent: Option<u32>) -> Result<Self> {
        let need = key_extent.unwrap_or(256).max(256);
        if need > MAX_TABLE {
            return Err(Error::invalid(
                "key range",
                need,
                format!("a permutation table covers at most {MAX_TABLE} lattice points per axis; use fewer colors or cells per tile"),
            ));
        }
        let size = need.next_power_of_two();
        // The angles are evenly spread, but in a seeded order: with the xor hash, neighbouring
        // hash values share high bits, and gradients in angle order would correlate with them.
        let g2 = super::circle_gradients(permutation(256, seed, 24), 1.0);
        let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
        let g3 = permutation(256, seed, 25)
            .into_iter()
            .map(|k| {
                let z = 1.0 - (2 * k + 1) as f64 / 256.0;
                let r = (1.0 - z * z).sqrt();
                let a = golden * k as f64;
                [(r * a.cos()) as f32, (r * a.sin()) as f32, z as f32]
            })
            .collect();
        Ok(BetterGradientNoise {
            px: permutation(size, seed, 21),
            py: permutation(size, seed, 22),
            pz: permutation(size, seed, 23),
            mask: size - 1,
            g2,
            g3,
        })
    }

    /// The key range per axis within which keys never alias.
    pub fn period(&self) -> u32 {
        self.mask + 1
    }

    /// The 2D noise's tables, `(Px, Py, gradients)`, for shaders that must hash the same way.
    pub fn tables2(&self) -> (&[u32], &[u32], &[[f32; 2]]) {
        (&self.px, &self.py, &self.g2)
    }

    /// The 3D noise's tables, `(Px, Py, Pz, gradients)`, for shaders that must hash the same way.
    pub fn tables3(&self) -> (&[u32], &[u32], &[u32], &[[f32; 3]]) {
        (&self.px, &self.py, &self.pz, &self.g3)
    }

    #[inline]
    fn hash2(&self, k: [i32; 2]) -> u32 {
        let m = self.mask;
        self.px[(k[0] as u32 & m) as usize] ^ self.py[(k[1] as u32 & m) as usize]
    }

    /// The 2D gradient at a lattice key.
    #[inline]
    pub fn gradient2(&self, key: [i32; 2]) -> [f32; 2] {
        self.g2[(self.hash2(key) & 255) as usize]
    }

    #[inline]
    fn gradient3(&self, k: [i32; 3]) -> [f32; 3] {
        let m = self.mask;
        let h = self.px[(k[0] as u32 & m) as usize]
            ^ self.py[(k[1] as u32 & m) as usize]
            ^ self.pz[(k[2] as u32 & m) as usize];
        self.g3[(h & 255) as usize]
    }
}

/// The 4x4 lattice points around a point's cell in `eval`'s order (rows `dj`, then `di`).
const OFFSETS: [[i32; 2]; 16] = {
    let mut o = [[0; 2]; 16];
    let mut k = 0;
    while k < 16 {
        o[k] = [(k % 4) as i32 - 1, (k / 4) as i32 - 1];
        k += 1;
    }
    o
};

/// Points per pass of `eval_many` (its scratch stays in L1).
const CHUNK: usize = 256;

thread_local!(static KEYS: std::cell::RefCell<BatchKeys> = std::cell::RefCell::new(BatchKeys::default()));

/// One lattice point's term, `w (g . d)` as `gx (w dx) + gy (w dy)`: the weighted offset
/// `w d` depends on the pixel's place in its cell only, so the map's rows compute it once per
/// place and row rather than per pixel (`fill_rows`). Every 2D path (and the WGSL library)
/// computes it in this order, so they agree bit for bit.
#[inline]
fn term(g: [f32; 2], dx: f32, dy: f32) -> f32 {
    let w = kernel(dx * dx + dy * dy);
    g[0] * (w * dx) + g[1] * (w * dy)
}

impl Noise2 for BetterGradientNoise {
    fn reach(&self) -> Reach {
        Reach::Lattice { rows: 1 }
    }

    fn eval<A: Address2>(&self, addr: &A, cell: [i32; 2], frac: [f32; 2]) -> f32 {
        let mut acc = 0.0f32;
        for dj in -1..=2 {
            let dy = frac[1] - dj as f32;
            for di in -1..=2 {
                let g = self.gradient2(addr.key(cell[0] + di, cell[1] + dj));
                acc += term(g, frac[0] - di as f32, dy);
            }
        }
        acc * SCALE2
    }

    /// The 16 keys of every point from [`Address2::keys_around`], then one lane loop per lattice
    /// offset (hash, gradient, kernel term, added in `eval`'s order): identical output.
    fn eval_many<A: Address2>(&self, addr: &A, p: &Points, out: &mut [f32]) {
        self.eval_many_at(crate::simd::level(), addr, p, out)
    }

    /// Precomputes the gradients of the lattice under the rows (one point before, two after
    /// each covered cell). A pixel's offsets from its 16 lattice points depend only on its
    /// place in its cell (`split_pixel`), so for each row the weighted offsets `w dx`, `w dy`
    /// of every lattice offset are computed once per place in the cell (or per pixel column,
    /// when the row is narrower than a cell); a run of the row's pixels in one lattice cell
    /// then shares its 16 gradients, and one lane loop over the run adds `gx (w dx) + gy (w dy)`
    /// in `eval`'s order: identical output, 4 operations a term. Rows where two corner points
    /// weigh 0 at every pixel skip those two terms (exact: adding +-0 changes no sum).
    fn fill_rows<A: Address2>(&self, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
        self.fill_rows_at(crate::simd::level(), addr, grid, y, out)
    }
}

impl BetterGradientNoise {
    /// [`Noise2::fill_rows`] with its kernels compiled for `level`.
    fn fill_rows_at<A: Address2>(&self, level: crate::simd::Level, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
        let rows = out.len() / grid.width;
        if rows == 0 {
            return;
        }
        let w = grid.width;
        let runs = grid_runs(grid);
        // Where each pixel's weighted offsets sit in the row's tables: its place in the cell, or
        // its column when a cell is wider than the row.
        let by_place = grid.cell as usize <= w;
        let places: Vec<f32> =
            if by_place { cell_places(grid.cell, w) } else { row_columns(grid).iter().map(|c| c.1).collect() };
        let slot = |c: usize| if by_place { (grid.x0 + c as i64).rem_euclid(grid.cell as i64) as usize } else { c };
        let n = places.len();
        let slots: Vec<usize> = runs.iter().map(|&(start, _, _)| slot(start)).collect();
        let cx0 = runs[0].2 - 1;
        let lw = (runs[runs.len() - 1].2 + 2 - cx0 + 1) as usize;
        let cy0 = split_pixel(y, grid.cell).0 - 1;
        let cy1 = split_pixel(y + rows as i64 - 1, grid.cell).0 + 2;
        let lh = (cy1 - cy0 + 1) as usize;
        let mut lattice = Vec::with_capacity(lw * lh);
        addr.for_each_key(cx0, lw, cy0, lh, |_, _, key| lattice.push(self.gradient2(key)));
        // Each run's 16 gradients, gathered again only when the rows enter another lattice row.
        let mut gathered: Option<(usize, Vec<[[f32; 2]; 16]>)> = None;
        ROW_TABLES.with_borrow_mut(|tables| {
            tables.prepare(level, grid.cell, n, by_place);
            for (r, row) in out.chunks_mut(w).enumerate() {
                let (cy, fy) = split_pixel(y + r as i64, grid.cell);
                let first = (cy - 1 - cy0) as usize;
                let place = (y + r as i64).rem_euclid(grid.cell as i64) as usize;
                let (wd, skip) = tables.row(level, &places, place, fy);
                if gathered.as_ref().map_or(true, |g| g.0 != first) {
                    let lines = &lattice[first * lw..(first + 4) * lw];
                    let gs = runs
                        .iter()
                        .map(|&(_, _, cx)| {
                            let col = (cx - 1 - cx0) as usize;
                            std::array::from_fn(|o| lines[(o / 4) * lw + col + o % 4])
                        })
                        .collect();
                    gathered = Some((first, gs));
                }
                let gs = &gathered.as_ref().expect("gathered above").1;
                row_runs(level, &runs, &slots, gs, wd, n, skip, row);
            }
        });
    }
}

thread_local!(static ROW_TABLES: std::cell::RefCell<RowTables> = std::cell::RefCell::new(RowTables::default()));

/// Largest cell whose rows' tables [`RowTables`] keeps (32 x 64 x 64 floats, 512 KiB a thread).
const MAX_KEPT_CELL: u32 = 64;

/// The weighted offsets of a row ([`weighted_offsets`]) and the terms it may skip, for each
/// place of the row in its cell: rows at the same place in their cells have the same tables, so
/// a thread computes them once per cell size (and SIMD level, which the tests vary) instead of
/// once per row of every block. Rows of cells wider than [`MAX_KEPT_CELL`], or narrower than
/// the row's cell, are computed each time in one table.
///
/// Every table starts on a 64-byte boundary ([`AlignedVec`]): the run loop's vector loads then
/// never straddle two cache lines (with the allocator's 16-byte alignment they did, and the map
/// took a quarter longer).
#[derive(Default)]
struct RowTables {
    /// The level and cell size whose tables are kept, one a place; `None`: one table, computed
    /// for each row.
    key: Option<(crate::simd::Level, u32)>,
    /// Floats per place's table: `32 n`, rounded up to whole 64-byte lines.
    stride: usize,
    wd: AlignedVec,
    /// Per place: whether its table is computed, and which corner terms its row skips.
    done: Vec<Option<Skip>>,
}

impl RowTables {
    /// Sets up for rows of cells of `cell` pixels whose tables have `n` slots.
    fn prepare(&mut self, level: crate::simd::Level, cell: u32, n: usize, by_place: bool) {
        let keep = by_place && cell <= MAX_KEPT_CELL;
        if keep && self.key == Some((level, cell)) {
            return;
        }
        self.key = keep.then_some((level, cell));
        let tables = if keep { cell as usize } else { 1 };
        self.stride = (32 * n).next_multiple_of(16);
        self.wd.resize_zeroed(self.stride * tables);
        self.done.clear();
        self.done.resize(tables, None);
    }

    /// The tables of a row at `place` in its cell, at y offset `fy`, and the corner terms it skips.
    fn row(&mut self, level: crate::simd::Level, places: &[f32], place: usize, fy: f32) -> (&[f32], Skip) {
        let n = places.len();
        let keep = self.key.is_some();
        let t = if keep { place } else { 0 };
        let at = self.stride * t;
        let skip = match self.done[t] {
            Some(skip) if keep => skip,
            _ => {
                let wd = &mut self.wd[at..at + 32 * n];
                weighted_offsets(level, places, fy, wd);
                // Corner terms whose weight is 0 at every place of the row (at distance 2 or
                // more from every pixel): skipped, which is exact, since a sum started at +0 is
                // never -0 and adding +-0 to it changes nothing.
                let zero = |o: usize| wd[2 * o * n..(2 * o + 2) * n].iter().all(|&v| v == 0.0);
                let skip = if zero(0) && zero(3) {
                    Skip::Top
                } else if zero(12) && zero(15) {
                    Skip::Bottom
                } else {
                    Skip::None
                };
                self.done[t] = Some(skip);
                skip
            }
        };
        (&self.wd[at..at + 32 * n], skip)
    }
}

/// For each lattice offset `o` (rows `dj`, then `di`) and each x offset `fx[s]` in a cell at
/// y offset `fy`: `w dx` at `wd[2 o n + s]` and `w dy` at `wd[(2 o + 1) n + s]`, with `d` the
/// offset from the lattice point and `w` the kernel ([`term`]'s operations, the branch a select).
#[inline(always)]
fn weighted_offsets_kernel(fx: &[f32], fy: f32, wd: &mut [f32]) {
    let n = fx.len();
    for (o, wd) in wd.chunks_exact_mut(2 * n).take(16).enumerate() {
        let (ox, oy) = ((o % 4) as f32 - 1.0, (o / 4) as f32 - 1.0);
        let dy = fy - oy;
        let dy2 = dy * dy;
        let (wx, wy) = wd.split_at_mut(n);
        for s in 0..n {
            let dx = fx[s] - ox;
            let d2 = dx * dx + dy2;
            let t = 1.0 - 0.25 * d2;
            let t2 = t * t;
            let w = t2 * t2 * (4.0 * t - 3.0);
            let w = if d2 < 4.0 { w } else { 0.0 };
            wx[s] = w * dx;
            wy[s] = w * dy;
        }
    }
}

crate::multiversion!(fn weighted_offsets => weighted_offsets_kernel(fx: &[f32], fy: f32, wd: &mut [f32]));

/// Which terms a row's runs skip, their weights being 0 at every pixel: none, the top corners
/// (lattice offsets 0 and 3), or the bottom ones (12 and 15).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Skip {
    None,
    Top,
    Bottom,
}

/// Whether lattice offset `o` is skipped under `SKIP` (0 none, 1 top corners, 2 bottom ones).
#[inline(always)]
const fn skipped<const SKIP: u8>(o: usize) -> bool {
    match SKIP {
        1 => o == 0 || o == 3,
        2 => o == 12 || o == 15,
        _ => false,
    }
}

/// `out[k]` = the 2D noise at the pixel whose weighted offsets sit at slot `s + k` of `wd`
/// ([`weighted_offsets`], `n` slots a table), in a lattice cell with gradients `g`: the terms
/// added in `eval`'s order (the same bits).
#[inline(always)]
fn cell_run_kernel<const SKIP: u8>(g: &[[f32; 2]; 16], wd: &[f32], n: usize, s: usize, out: &mut [f32]) {
    let len = out.len();
    // Every slot read below is `t n + s + k` with `t < 32`, `k < len`.
    assert!(s + len <= n && wd.len() >= 32 * n, "run of {len} at slot {s} of {n}");
    // SAFETY: in bounds by the assertion above.
    let at = |t: usize, k: usize| unsafe { *wd.get_unchecked(t * n + s + k) };
    // Blocks of 32 pixels, then 16, then single ones: a block's sums stay in registers through
    // the 16 terms, and 32 lanes are 2 (AVX-512) or 4 (AVX2) independent chains of additions,
    // which hide the latency of each addition.
    let k = lane_blocks::<32, SKIP>(g, &at, 0, out);
    let k = lane_blocks::<16, SKIP>(g, &at, k, out);
    lane_blocks::<1, SKIP>(g, &at, k, out);
}

/// Pixels `k0..` of `out` in blocks of `L` while whole blocks fit; returns where it stopped.
#[inline(always)]
fn lane_blocks<const L: usize, const SKIP: u8>(
    g: &[[f32; 2]; 16],
    at: &impl Fn(usize, usize) -> f32,
    mut k0: usize,
    out: &mut [f32],
) -> usize {
    while k0 + L <= out.len() {
        let mut acc = [0.0f32; L];
        for (o, gr) in g.iter().enumerate() {
            if skipped::<SKIP>(o) {
                continue;
            }
            for (l, a) in acc.iter_mut().enumerate() {
                *a += gr[0] * at(2 * o, k0 + l) + gr[1] * at(2 * o + 1, k0 + l);
            }
        }
        for (v, a) in out[k0..k0 + L].iter_mut().zip(acc) {
            *v = a * SCALE2;
        }
        k0 += L;
    }
    k0
}

/// A row's runs of pixels in one lattice cell ([`grid_runs`]), run `i` with gradients `gs[i]`
/// and its first pixel's weighted offsets at slot `slots[i]`: one call a row.
#[inline(always)]
fn row_runs_kernel(
    runs: &[(usize, usize, i32)],
    slots: &[usize],
    gs: &[[[f32; 2]; 16]],
    wd: &[f32],
    n: usize,
    skip: Skip,
    row: &mut [f32],
) {
    #[inline(always)]
    fn each<const SKIP: u8>(
        runs: &[(usize, usize, i32)],
        slots: &[usize],
        gs: &[[[f32; 2]; 16]],
        wd: &[f32],
        n: usize,
        row: &mut [f32],
    ) {
        for ((&(start, end, _), &s), g) in runs.iter().zip(slots).zip(gs) {
            cell_run_kernel::<SKIP>(g, wd, n, s, &mut row[start..end]);
        }
    }
    match skip {
        Skip::None => each::<0>(runs, slots, gs, wd, n, row),
        Skip::Top => each::<1>(runs, slots, gs, wd, n, row),
        Skip::Bottom => each::<2>(runs, slots, gs, wd, n, row),
    }
}

crate::multiversion!(fn row_runs => row_runs_kernel(
    runs: &[(usize, usize, i32)], slots: &[usize], gs: &[[[f32; 2]; 16]], wd: &[f32], n: usize, skip: Skip, row: &mut [f32],
));

impl BetterGradientNoise {
    /// [`Noise2::eval_many`] with its kernel compiled for `level`.
    fn eval_many_at<A: Address2>(&self, level: crate::simd::Level, addr: &A, p: &Points, out: &mut [f32]) {
        let g: &[[f32; 2]; 256] = self.g2.as_slice().try_into().expect("256 gradients");
        KEYS.with_borrow_mut(|keys| {
            for (c, out) in out.chunks_mut(CHUNK).enumerate() {
                let r = c * CHUNK..c * CHUNK + out.len();
                addr.keys_around(&p.cx[r.clone()], &p.cy[r.clone()], &OFFSETS, keys);
                points(level, [&self.px, &self.py], self.mask, g, &keys.x, &keys.y, &p.fx[r.clone()], &p.fy[r], out);
            }
        })
    }
}

/// `out[k]` = the 2D noise at point `k` (offsets `fx, fy`), lattice point `o`'s key at `o * n + k`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn points_kernel(
    pxy: [&Vec<u32>; 2],
    mask: u32,
    g: &[[f32; 2]; 256],
    kx: &[i32],
    ky: &[i32],
    fx: &[f32],
    fy: &[f32],
    out: &mut [f32],
) {
    let n = out.len();
    let (px, py) = (pxy[0].as_slice(), pxy[1].as_slice());
    // The tables hold `mask + 1` entries, so every masked index below is in bounds.
    assert!(px.len() > mask as usize && py.len() > mask as usize);
    let (fx, fy) = (&fx[..n], &fy[..n]);
    out.fill(0.0);
    for (o, d) in OFFSETS.iter().enumerate() {
        let (kx, ky) = (&kx[o * n..(o + 1) * n], &ky[o * n..(o + 1) * n]);
        let (ox, oy) = (d[0] as f32, d[1] as f32);
        for k in 0..n {
            // SAFETY: indices are masked to `mask`, below both tables' lengths (asserted).
            let h = unsafe {
                px.get_unchecked((kx[k] as u32 & mask) as usize) ^ py.get_unchecked((ky[k] as u32 & mask) as usize)
            };
            let gr = g[(h & 255) as usize];
            let (dx, dy) = (fx[k] - ox, fy[k] - oy);
            // `term` with the kernel's branch as a select (same operations, same bits).
            let d2 = dx * dx + dy * dy;
            let t = 1.0 - 0.25 * d2;
            let t2 = t * t;
            let w = t2 * t2 * (4.0 * t - 3.0);
            let w = if d2 < 4.0 { w } else { 0.0 };
            out[k] += gr[0] * (w * dx) + gr[1] * (w * dy);
        }
    }
    for o in out.iter_mut() {
        *o *= SCALE2;
    }
}

crate::multiversion!(fn points => points_kernel(
    pxy: [&Vec<u32>; 2], mask: u32, g: &[[f32; 2]; 256], kx: &[i32], ky: &[i32], fx: &[f32], fy: &[f32], out: &mut [f32],
));

impl Noise3 for BetterGradientNoise {
    fn eval3<A: Address3>(&self, addr: &A, cell: [i32; 3], frac: [f32; 3]) -> f32 {
        let mut acc = 0.0f32;
        for dk in -1..=2 {
            let dz = frac[2] - dk as f32;
            for dj in -1..=2 {
                let dy = frac[1] - dj as f32;
                for di in -1..=2 {
                    let dx = frac[0] - di as f32;
                    let d2 = dx * dx + dy * dy + dz * dz;
                    if d2 < 4.0 {
                        let g = self.gradient3(addr.key(cell[0] + di, cell[1] + dj, cell[2] + dk));
                        acc += kernel(d2) * (g[0] * dx + g[1] * dy + g[2] * dz);
                    }
                }
            }
        }
        acc * SCALE3
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::address::{Periodic, Unbounded};
    use crate::hash::SplitMix64;

    /// `w` as a function of the distance `r`.
    fn w(r: f64) -> f64 {
        kernel((r * r) as f32) as f64
    }

    #[test]
    fn kernel_weighs_one_at_zero_and_meets_zero_smoothly_at_two() {
        assert_eq!(w(0.0), 1.0);
        assert_eq!(w(2.0), 0.0);
        assert_eq!(w(2.5), 0.0);
        // dw/dr at r = 0 and r = 2 (one-sided differences): both vanish.
        let h = 1e-3;
        assert!(((w(h) - w(0.0)) / h).abs() < 0.01);
        assert!(((w(2.0) - w(2.0 - h)) / h).abs() < 1e-6);
        // Exact polynomial check in f64: w(0) = w'(0) = 0, w(1) = 1.
        let p = |t: f64| 4.0 * t.powi(5) - 3.0 * t.powi(4);
        let dp = |t: f64| 20.0 * t.powi(4) - 12.0 * t.powi(3);
        assert_eq!((p(0.0), dp(0.0), p(1.0)), (0.0, 0.0, 1.0));
        // Sign change at r = 1 (t = 3/4): the negative lobe.
        assert!(w(0.99) > 0.0 && w(1.01) < 0.0);
    }

    #[test]
    fn lattice_points_on_the_line_dominate_and_values_are_bounded() {
        let n = BetterGradientNoise::new(3, None).unwrap();
        let mut rng = SplitMix64::new(2);
        let mut max = 0.0f32;
        for _ in 0..20000 {
            let c = [rng.below(1000) as i32 - 500, rng.below(1000) as i32 - 500];
            let f = [rng.below(1 << 20) as f32 / (1 << 20) as f32, rng.below(1 << 20) as f32 / (1 << 20) as f32];
            max = max.max(n.eval(&Unbounded, c, f).abs());
        }
        assert!(max <= 1.0, "{max}");
        assert!(max > 0.3, "{max}");
    }

    #[test]
    fn three_d_is_bounded_and_periodic() {
        let n = BetterGradientNoise::new(5, Some(16)).unwrap();
        let a = Periodic::new(16).unwrap();
        let mut rng = SplitMix64::new(3);
        for _ in 0..2000 {
            let c = [rng.below(64) as i32 - 32, rng.below(64) as i32 - 32, rng.below(64) as i32 - 32];
            let f = [rng.below(1000) as f32 / 1000.0, rng.below(1000) as f32 / 1000.0, rng.below(1000) as f32 / 1000.0];
            let v = n.eval3(&a, c, f);
            assert!(v.abs() <= 1.0, "{v}");
            assert_eq!(v, n.eval3(&a, [c[0] + 16, c[1] - 32, c[2] + 48], f));
        }
    }

    /// `eval_many` equals `eval` bit for bit at every SIMD level, unbounded, periodic and on
    /// the Wang plane and map (points on cell and tile borders included).
    #[test]
    fn eval_many_equals_eval_at_every_level() {
        use crate::address::{MapColors, PlaneColors, Wang};
        use crate::tiling::{MappingSpec, TileMapping, WeiLayout};
        let mut rng = SplitMix64::new(9);
        let n = 700;
        let mut p = Points::default();
        let xs: Vec<f64> =
            (0..n).map(|k| (rng.below(1 << 20) as f64 - 5e5) / if k % 3 == 0 { 1.0 } else { 512.0 }).collect();
        let ys: Vec<f64> =
            (0..n).map(|k| (rng.below(1 << 20) as f64 - 5e5) / if k % 5 == 0 { 2.0 } else { 256.0 }).collect();
        p.split(&xs, &ys, 1.0);
        let m = TileMapping::new(&MappingSpec::Pcg, 3, 4).unwrap();
        let plane = Wang::new(PlaneColors::new(m), 7, 1, Reach::Lattice { rows: 1 }).unwrap();
        let map = Wang::new(MapColors::new(WeiLayout::new(2).unwrap()), 6, 2, Reach::Lattice { rows: 1 }).unwrap();
        let periodic = Periodic::new(40).unwrap();
        fn check<A: Address2>(noise: &BetterGradientNoise, a: &A, p: &Points) {
            for level in crate::simd::available() {
                let mut got = vec![0.0; p.len()];
                noise.eval_many_at(level, a, p, &mut got);
                for k in 0..p.len() {
                    let want = noise.eval(a, [p.cx[k], p.cy[k]], [p.fx[k], p.fy[k]]);
                    assert_eq!(got[k].to_bits(), want.to_bits(), "{level:?} point {k}");
                }
            }
        }
        for seed in [0, 7] {
            let u = BetterGradientNoise::new(seed, None).unwrap();
            check(&u, &Unbounded, &p);
            check(&BetterGradientNoise::new(seed, Some(40)).unwrap(), &periodic, &p);
            check(&BetterGradientNoise::new(seed, plane.key_extent()).unwrap(), &plane, &p);
            check(&BetterGradientNoise::new(seed, map.key_extent()).unwrap(), &map, &p);
        }
    }

    /// The map rows' path equals per-pixel evaluation bit for bit at every SIMD level: rows
    /// wider than a cell (weighted offsets per place in the cell) and narrower (per column),
    /// starting anywhere in a cell, runs of 32, 16 and single pixels, Wang map and unbounded.
    #[test]
    fn fill_rows_equals_per_pixel_evaluation() {
        use crate::address::{MapColors, Wang};
        use crate::tiling::WeiLayout;
        let map = Wang::new(MapColors::new(WeiLayout::new(2).unwrap()), 6, 2, Reach::Lattice { rows: 1 }).unwrap();
        let noise = BetterGradientNoise::new(3, map.key_extent()).unwrap();
        for (x0, width, cell, y) in [
            (0, 96, 8, 0),
            (-13, 70, 16, 5),
            (3, 5, 16, -9),
            (-40, 33, 64, 17),
            (7, 1, 3, 2),
            (0, 130, 48, 4),
            (5, 100, 32, 3),
            // A thread keeps the tables of cells up to 64 px: these rows reuse those of the
            // rows above (places 3 to 5) and add others; cells of 100 px are not kept.
            (0, 64, 32, 35),
            (-7, 64, 32, 30),
            (0, 200, 100, 1),
        ] {
            let grid = Grid { x0, y0: y, width, cell };
            let rows = 3;
            let (mut fast, mut slow) = (vec![0.0; width * rows], vec![0.0; width * rows]);
            for level in crate::simd::available() {
                noise.fill_rows_at(level, &map, &grid, y, &mut fast);
                crate::noise::fill_rows_per_pixel(&noise, &map, &grid, y, &mut slow);
                assert!(
                    fast.iter().zip(&slow).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "{level:?} x0 {x0} width {width} cell {cell}"
                );
                noise.fill_rows_at(level, &Unbounded, &grid, y, &mut fast);
                crate::noise::fill_rows_per_pixel(&noise, &Unbounded, &grid, y, &mut slow);
                assert!(
                    fast.iter().zip(&slow).all(|(a, b)| a.to_bits() == b.to_bits()),
                    "{level:?} unbounded x0 {x0} cell {cell}"
                );
            }
        }
    }

    #[test]
    fn tables_cover_the_key_range() {
        assert_eq!(BetterGradientNoise::new(1, None).unwrap().period(), 256);
        assert_eq!(BetterGradientNoise::new(1, Some(300)).unwrap().period(), 512);
        assert!(BetterGradientNoise::new(1, Some(MAX_TABLE + 1)).is_err());
        for g in BetterGradientNoise::new(1, None).unwrap().g3 {
            let l = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
            assert!((l - 1.0).abs() < 1e-6);
        }
    }
}
