//! Gabor noise (Lagae, Lefebvre, Drettakis & Dutré 2009): sparse convolution of Gabor kernels
//! `g(x, y) = K exp(-pi a^2 (x^2 + y^2)) cos(2 pi F0 (x cos w0 + y sin w0))`, anisotropic
//! (one orientation `w0`) or isotropic (an orientation drawn per impulse).
//!
//! The kernel is truncated where its envelope falls to 5 %, at radius
//! `r = sqrt(-ln 0.05 / pi) / a`, and the plane is cut into cells of side `r`: a point reads
//! the impulses of its cell and the 8 around it (`Reach::Cells { cells: 1 }`). Each cell's
//! impulses come from a generator seeded by its *key* (`morton(key) + offset`, 0 replaced by
//! 1, then the multiplicative LCG `x *= 3039177861 mod 2^32` with uniforms `x / 2^32`, as in
//! the reference): Poisson count of mean `lambda r^2` by Knuth's product method, where
//! `lambda = impulses / (pi r^2)`; then per impulse position `(u, v)` uniform in the cell,
//! weight uniform in `[-1, 1]` and, isotropic only, orientation uniform in `[0, 2 pi)`.
//! Values are divided by the analytic standard deviation,
//! `sigma^2 = lambda / 3 * K^2 / (4 a^2) * (1 + exp(-2 pi F0^2 / a^2))`, so they have unit
//! variance (truncation removes about 0.25 % of it).
//!
//! **Cell size and `a`.** The grid cell must be a whole number of pixels that divides the tile
//! (`w_t = n_c * w_c * K^2` for the whole map), so the cell size in pixels is the single source
//! of truth: by default `a = sqrt(-ln 0.05 / pi) / cell_size`. A user who gives `a` must give
//! one whose radius is the cell size within 1e-9 pixels; otherwise the error names the
//! `a` that fits the cell size and the nearest whole cell size for the `a` given. (The
//! reference's `a = 0.05` has `r = 19.53` pixels; cell size 20 gives `a = 0.0488`.)
//!
//! **Keys.** Morton codes interleave 16 bits per axis into 32, so keys alias beyond 65536
//! cells per axis: Wang and periodic key ranges must fit (checked), and unbounded noise repeats
//! every 65536 cells (negative keys wrap as `i32 as u32`). The offset is a hash of the seed
//! rather than the seed itself, so that nearby seeds are not shifted copies of each other.

use super::cell_block::{CellBlock, NEIGHBOURS};
use super::{grid_runs, row_columns, split_pixel, Grid, Noise2};
use crate::address::{Address2, Reach};
use crate::error::{Error, Param, Result};
use crate::hash::pcg3d;
use std::f64::consts::PI;

/// The envelope value at the truncation radius.
pub const ENVELOPE_CUTOFF: f64 = 0.05;

/// Morton codes hold 16 bits per axis.
pub const MAX_KEY_EXTENT: u32 = 1 << 16;

/// Largest mean impulse count per kernel accepted.
pub const MAX_IMPULSES: f64 = 1000.0;
/// Fewest impulses per kernel area: the benchmark's "no impulses" case; fewer would make the
/// normalisation 1/sqrt(variance) overflow f32.
pub const MIN_IMPULSES: f64 = 1e-12;
/// Accepted kernel magnitudes K (K^2 must stay a normal f64).
pub const MAGNITUDE_RANGE: (f64, f64) = (1e-100, 1e100);
/// Highest frequency F0 in cycles per pixel: Nyquist (higher ones only alias).
pub const MAX_F0: f64 = 0.5;

/// Kernel radius in pixels for bandwidth `a` (per pixel).
pub fn radius_for(a: f64) -> f64 {
    (-ENVELOPE_CUTOFF.ln() / PI).sqrt() / a
}

/// The bandwidth `a` whose kernel radius is `cell` pixels.
pub fn a_for_cell(cell: f64) -> f64 {
    (-ENVELOPE_CUTOFF.ln() / PI).sqrt() / cell
}

/// The parameters of Gabor noise, in pixel units, for the first octave.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaborParams {
    /// Kernel magnitude `K` (cancels out of the normalised value; kept for fidelity).
    pub magnitude: f64,
    /// Bandwidth per pixel; `None` derives it from the cell size.
    pub a: Option<f64>,
    /// Frequency in cycles per pixel.
    pub f0: f64,
    /// Orientation in radians (anisotropic only).
    pub omega0: f64,
    /// Mean number of impulses per kernel area `pi r^2`.
    pub impulses: f64,
    /// Isotropic: an orientation drawn per impulse instead of `omega0`.
    pub isotropic: bool,
}

impl Default for GaborParams {
    /// The reference's defaults (with `a` taken from the cell size).
    fn default() -> Self {
        GaborParams { magnitude: 1.0, a: None, f0: 0.0625, omega0: PI / 4.0, impulses: 64.0, isotropic: false }
    }
}

/// One impulse, in the cell units of the cell that holds it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Impulse {
    x: f32,
    y: f32,
    weight: f32,
    /// Angular frequency vector in radians per cell unit.
    fx: f32,
    fy: f32,
}

/// Gabor noise on a grid of `cell`-pixel cells.
#[derive(Debug, Clone)]
pub struct GaborNoise {
    cell: u32,
    /// Knuth's threshold `exp(-mean)` for the per-cell Poisson count.
    exp_neg_mean: f64,
    /// `pi a^2 cell^2`: the envelope exponent per squared cell unit.
    env: f32,
    /// Orientation frequency vector (anisotropic), radians per cell unit.
    freq: [f32; 2],
    /// `2 pi F0 cell` (isotropic impulses turn it by their own angle).
    freq_norm: f64,
    isotropic: bool,
    offset: u32,
    /// `K / sigma`.
    scale: f32,
}

/// A Gabor noise's numbers after every derivation from its parameters: what the evaluation
/// reads (the shader library's blob is written from them, docs/shaders.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaborConstants {
    /// Knuth's threshold `exp(-mean)` for the per-cell Poisson count.
    pub exp_neg_mean: f64,
    /// `pi a^2 cell^2`: the envelope exponent per squared cell unit.
    pub envelope: f32,
    /// Orientation frequency vector (anisotropic), radians per cell unit.
    pub frequency: [f32; 2],
    /// `2 pi F0 cell` as f32 (isotropic impulses turn it by their own angle).
    pub frequency_norm: f32,
    /// Whether each impulse draws its own orientation.
    pub isotropic: bool,
    /// The per-noise offset of the impulse hash (from the seed).
    pub offset: u32,
    /// `K / sigma`: the normalisation to unit standard deviation.
    pub scale: f32,
}

/// The multiplicative LCG of the reference.
pub(super) struct Lcg(pub(super) u32);

impl Lcg {
    #[inline]
    pub(super) fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(3039177861);
        self.0 as f64 / 4294967296.0
    }
}

/// Interleaves the low 16 bits of `x` (even bits) and `y` (odd bits).
pub fn morton(x: u32, y: u32) -> u32 {
    fn spread(v: u32) -> u32 {
        let mut v = v & 0xffff;
        v = (v | (v << 8)) & 0x00ff_00ff;
        v = (v | (v << 4)) & 0x0f0f_0f0f;
        v = (v | (v << 2)) & 0x3333_3333;
        (v | (v << 1)) & 0x5555_5555
    }
    spread(x) | (spread(y) << 1)
}

/// cos(x) in f32 from + and * only, bit for bit what the shaders compute (`wn_cos` of
/// shaders/gabor.wgsl): a GPU's own `cos` is only bounded to 2^-11 absolute on [-pi, pi]
/// (Vulkan, WebGPU) and errs 1.9e-4 on SwiftShader at Gabor's arguments, which would break
/// CPU = GPU within 1e-5. x - n 2 pi with n = floor(x / 2 pi + 1/2) (Cody-Waite: n * 6.28125
/// and the first difference are exact for |x| < 2^17), then the Taylor polynomial to r^16 on
/// [-pi, pi]: within 1e-6 of cos (measured 5.9e-7 for |x| <= 200, Horner's rounding near
/// |r| = pi; tests::cos_f32_is_within_1e_6).
#[inline(always)]
pub fn cos_f32(x: f32) -> f32 {
    let n = (x * 0.159_154_94 + 0.5).floor();
    let r = (x - n * 6.28125) - n * 0.001_935_307_2;
    let z = r * r;
    let mut c = 4.779_477_3e-14_f32;
    c = c * z - 1.147_074_6e-11;
    c = c * z + 2.087_675_7e-9;
    c = c * z - 2.755_731_9e-7;
    c = c * z + 2.480_158_7e-5;
    c = c * z - 0.001_388_888_9;
    c = c * z + 0.041_666_668;
    c = c * z - 0.5;
    c * z + 1.0
}

/// exp(x) in f32 from +, *, a select and bit operations, so that lane loops vectorize it (a
/// libm call keeps a loop scalar) and every SIMD level computes the same bits. x is clamped to
/// [-87, 88] (the result stays a normal f32); n = x / ln 2 rounded to nearest by adding and
/// subtracting 1.5 * 2^23, r = x - n ln 2 (Cody-Waite: n * LN2_HI is exact for |n| < 2^9), the
/// Taylor polynomial to r^7 on |r| <= ln 2 / 2 (truncation 5e-9 relative), then times 2^n built
/// in the exponent bits: within 2e-7 relative of exp (measured 9.9e-8 on [-87, 88] in steps of
/// 1e-4; tests::exp_f32_is_within_2e_7).
#[inline(always)]
pub fn exp_f32(x: f32) -> f32 {
    const SHIFT: f32 = 12_582_912.0; // 1.5 * 2^23
    const LN2_HI: f32 = 0.693_145_75; // 0x3f317200: 15 significant bits
    const LN2_LO: f32 = 1.428_606_8e-6;
    let x = x.clamp(-87.0, 88.0);
    let t = x * std::f32::consts::LOG2_E + SHIFT;
    let n = t - SHIFT;
    let r = (x - n * LN2_HI) - n * LN2_LO;
    let mut p = 1.0 / 5040.0_f32;
    p = p * r + 1.0 / 720.0;
    p = p * r + 1.0 / 120.0;
    p = p * r + 1.0 / 24.0;
    p = p * r + 1.0 / 6.0;
    p = p * r + 0.5;
    p = p * r + 1.0;
    p = p * r + 1.0;
    // t's low mantissa bits hold n + 2^22: 2^n's exponent field is n + 127.
    let scale = f32::from_bits((t.to_bits().wrapping_sub(0x4b40_0000).wrapping_add(127)) << 23);
    p * scale
}

/// sin(x) = cos(x - pi/2) in f32, as `wn_sin`.
#[inline]
pub fn sin_f32(x: f32) -> f32 {
    cos_f32(x - std::f32::consts::FRAC_PI_2)
}

/// Knuth's product method; the cap only guards against a degenerate generator.
#[inline]
pub(super) fn poisson(rng: &mut Lcg, exp_neg_mean: f64) -> u32 {
    let mut n = 0;
    let mut t = rng.uniform();
    while t > exp_neg_mean && n < 4096 {
        n += 1;
        t *= rng.uniform();
    }
    n
}

/// A number for a message: scientific notation where plain digits would run long.
fn short(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-4..1e6).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        v.to_string()
    }
}

impl GaborNoise {
    /// Gabor noise for one octave: `cell` pixels per cell, `zoom` = first octave's cell size /
    /// this one's (frequencies and `a` scale with it), keys within `key_extent`.
    /// The numbers the evaluation reads.
    pub fn constants(&self) -> GaborConstants {
        GaborConstants {
            exp_neg_mean: self.exp_neg_mean,
            envelope: self.env,
            frequency: self.freq,
            frequency_norm: self.freq_norm as f32,
            isotropic: self.isotropic,
            offset: self.offset,
            scale: self.scale,
        }
    }

    /// The noise of `p` for an octave of `cell`-pixel cells, `zoom` times smaller than the
    /// first octave's (whose pixels `p`'s `a` and `f0` are given in); `key_extent` is the
    /// addressing's key range per axis, which Morton keys must cover. Refuses parameters out of
    /// range and an `a` that does not fit the cell size.
    pub fn new(p: &GaborParams, seed: u32, key_extent: Option<u32>, cell: u32, zoom: u32) -> Result<Self> {
        let finite_pos = |v: f64| v.is_finite() && v > 0.0;
        // Ranges where the normalisation's arithmetic holds: K^2 neither under- nor overflows,
        // 2 pi F0 r stays an angle f32 resolves, and 1/sqrt(variance) stays a finite f32.
        if !(MAGNITUDE_RANGE.0..=MAGNITUDE_RANGE.1).contains(&p.magnitude) {
            return Err(Error::param(
                Param::GaborMagnitude,
                short(p.magnitude),
                format!(
                    "accepted: {:e} to {:e} (values are normalised, so K cancels out)",
                    MAGNITUDE_RANGE.0, MAGNITUDE_RANGE.1
                ),
            ));
        }
        if !(p.f0.is_finite() && (0.0..=MAX_F0).contains(&p.f0)) {
            return Err(Error::param(
                Param::GaborFrequency,
                short(p.f0),
                format!("accepted: 0 to {MAX_F0} cycles per pixel (the Nyquist frequency)"),
            ));
        }
        if !p.omega0.is_finite() {
            return Err(Error::param(Param::GaborOrientation, p.omega0, "accepted: a finite angle in radians"));
        }
        if !(p.impulses.is_finite() && (MIN_IMPULSES..=MAX_IMPULSES).contains(&p.impulses)) {
            return Err(Error::param(
                Param::GaborImpulses,
                short(p.impulses),
                format!("accepted: at least {MIN_IMPULSES:e}, at most {MAX_IMPULSES} (below about 0.01 most cells hold no impulse and the map is mostly 0)"),
            ));
        }
        if cell == 0 || zoom == 0 {
            return Err(Error::param(Param::CellSize, cell, "accepted: a whole number of pixels >= 1"));
        }
        if let Some(e) = key_extent.filter(|&e| e > MAX_KEY_EXTENT) {
            return Err(Error::invalid(
                "key range",
                e,
                format!("Gabor cells are keyed by 32-bit Morton codes, which repeat every {MAX_KEY_EXTENT} cells per axis; use fewer colors or cells per tile"),
            ));
        }
        let zoom = zoom as f64;
        let w = cell as f64;
        let a = match p.a {
            None => a_for_cell(w),
            Some(a0) => {
                if !finite_pos(a0) {
                    return Err(Error::param(Param::GaborBandwidth, a0, "accepted: a finite number > 0 (per pixel)"));
                }
                let a = a0 * zoom;
                let r = radius_for(a);
                if (r - w).abs() > 1e-9 {
                    let w0 = w * zoom;
                    let r0 = radius_for(a0);
                    let near = r0.round().max(1.0);
                    return Err(Error::param(
                        Param::GaborBandwidth,
                        a0,
                        format!(
                            "its kernel radius sqrt(-ln 0.05 / pi) / a = {r0:.6} pixels must equal the cell size ({w0} pixels), a whole number of pixels that divides the tile (w_t = n_c * w_c * K^2): use a = {} for cell size {w0}, or cell size {near} with a = {}; or leave a out to derive it from the cell size",
                            a_for_cell(w0),
                            a_for_cell(near)
                        ),
                    ));
                }
                a
            }
        };
        let f0 = p.f0 * zoom;
        // Poisson mean per cell: lambda r^2 with lambda = impulses / (pi r^2).
        let mean = p.impulses / PI;
        let lambda = p.impulses / (PI * w * w);
        let variance =
            lambda / 3.0 * p.magnitude * p.magnitude / (4.0 * a * a) * (1.0 + (-2.0 * PI * f0 * f0 / (a * a)).exp());
        let freq_norm = 2.0 * PI * f0 * w;
        Ok(GaborNoise {
            cell,
            exp_neg_mean: (-mean).exp(),
            env: (PI * a * a * w * w) as f32,
            freq: [(freq_norm * p.omega0.cos()) as f32, (freq_norm * p.omega0.sin()) as f32],
            freq_norm,
            isotropic: p.isotropic,
            offset: pcg3d([seed, 0x6761_626f, 0x7221])[0],
            scale: (p.magnitude / variance.sqrt()) as f32,
        })
    }

    /// The grid cell (the kernel radius) in pixels.
    pub fn cell_size(&self) -> u32 {
        self.cell
    }

    /// Calls `f` with each impulse of the cell with this key, in generation order.
    #[inline]
    pub(super) fn impulses(&self, key: [i32; 2], mut f: impl FnMut(Impulse)) {
        let mut s = morton(key[0] as u32, key[1] as u32).wrapping_add(self.offset);
        if s == 0 {
            s = 1;
        }
        let mut rng = Lcg(s);
        let n = poisson(&mut rng, self.exp_neg_mean);
        for _ in 0..n {
            let x = rng.uniform() as f32;
            let y = rng.uniform() as f32;
            let weight = (rng.uniform() * 2.0 - 1.0) as f32;
            let [fx, fy] = if self.isotropic {
                // In f32 with cos_f32 / sin_f32, as the shaders (gabor.wgsl) compute it.
                let w = rng.uniform() as f32 * std::f32::consts::TAU;
                let norm = self.freq_norm as f32;
                [norm * cos_f32(w), norm * sin_f32(w)]
            } else {
                self.freq
            };
            f(Impulse { x, y, weight, fx, fy });
        }
    }

    /// One impulse's contribution at `(x, y)` in its cell's units; zero beyond the radius.
    #[inline]
    fn kernel(&self, imp: &Impulse, x: f32, y: f32) -> f32 {
        let dx = x - imp.x;
        let dy = y - imp.y;
        let d2 = dx * dx + dy * dy;
        if d2 < 1.0 {
            imp.weight * exp_f32(-self.env * d2) * cos_f32(imp.fx * dx + imp.fy * dy)
        } else {
            0.0
        }
    }
}

impl Noise2 for GaborNoise {
    fn reach(&self) -> Reach {
        Reach::Cells { cells: 1 }
    }

    fn eval<A: Address2>(&self, addr: &A, cell: [i32; 2], frac: [f32; 2]) -> f32 {
        let mut acc = 0.0f32;
        for (di, dj) in NEIGHBOURS {
            let key = addr.key(cell[0] + di, cell[1] + dj);
            let (x, y) = (frac[0] - di as f32, frac[1] - dj as f32);
            self.impulses(key, |imp| acc += self.kernel(&imp, x, y));
        }
        acc * self.scale
    }

    /// Generates each cell's impulses once for the block (its cells and a ring of one); then
    /// each row's runs of pixels in one cell sum their 9 cells' impulses with the pixels as
    /// lanes ([`run`]), in `eval`'s order and with its operations: identical output.
    fn fill_rows<A: Address2>(&self, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
        self.fill_rows_at(crate::simd::level(), addr, grid, y, out)
    }
}

impl GaborNoise {
    /// [`Noise2::fill_rows`] with its kernel compiled for `level`.
    fn fill_rows_at<A: Address2>(&self, level: crate::simd::Level, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
        let rows = out.len() / grid.width;
        if rows == 0 {
            return;
        }
        let block = CellBlock::for_rows(addr, grid, y, rows, 1, |key, v| self.impulses(key, |imp| v.push(imp)));
        let cols: Vec<(i32, f32)> = row_columns(grid);
        let fx: Vec<f32> = cols.iter().map(|c| c.1).collect();
        let runs = grid_runs(grid);
        for (r, row) in out.chunks_mut(grid.width).enumerate() {
            let (cy, fy) = split_pixel(y + r as i64, grid.cell);
            for &(start, end, cx) in &runs {
                let cells = NEIGHBOURS.map(|(di, dj)| block.cell(cx + di, cy + dj));
                for s in (start..end).step_by(RUN) {
                    let e = end.min(s + RUN);
                    run(level, self.env, self.scale, &cells, &fx[s..e], fy, &mut row[s..e]);
                }
            }
        }
    }
}

/// Most pixels [`run`] sums at once (its sums live on the stack).
const RUN: usize = 64;

/// `out[k]` = the noise at the pixel at x offset `fx[k]` (cell units, increasing), y offset `fy`
/// in a cell whose 3x3 neighbourhood (in [`NEIGHBOURS`] order) holds the impulses `cells`: each
/// impulse added to every lane with `GaborNoise::kernel`'s operations (its branch a select), in
/// `eval`'s order, so the bits are `eval`'s. An impulse that reaches none of the pixels is
/// skipped: its lanes would add +0.0, which leaves a sum started at +0.0 unchanged. The test is
/// exact: `dx` grows with the pixel and `d2` with `|dx|` (rounding is monotonic), so the least
/// `d2` of the lanes is the one at the nearer end of the run, or `dy^2` where `dx` changes sign.
#[inline(always)]
fn run_kernel(env: f32, scale: f32, cells: &[&[Impulse]; 9], fx: &[f32], fy: f32, out: &mut [f32]) {
    let n = out.len().min(RUN);
    let fx = &fx[..n];
    let mut sums = [0.0f32; RUN];
    let sums = &mut sums[..n];
    let (first, last) = (fx[0], fx[n - 1]);
    for (&(di, dj), imps) in NEIGHBOURS.iter().zip(cells) {
        let (di, y) = (di as f32, fy - dj as f32);
        for imp in imps.iter() {
            let dy = y - imp.y;
            let dy2 = dy * dy;
            let (dx0, dx1) = ((first - di) - imp.x, (last - di) - imp.x);
            let near = if dx0 > 0.0 {
                dx0
            } else if dx1 < 0.0 {
                dx1
            } else {
                0.0
            };
            if near * near + dy2 >= 1.0 {
                continue;
            }
            let fdy = imp.fy * dy;
            for (a, &x) in sums.iter_mut().zip(fx) {
                let dx = (x - di) - imp.x;
                let d2 = dx * dx + dy2;
                let v = imp.weight * exp_f32(-env * d2) * cos_f32(imp.fx * dx + fdy);
                *a += if d2 < 1.0 { v } else { 0.0 };
            }
        }
    }
    for (o, a) in out.iter_mut().zip(sums) {
        *o = *a * scale;
    }
}

crate::multiversion!(fn run => run_kernel(
    env: f32, scale: f32, cells: &[&[Impulse]; 9], fx: &[f32], fy: f32, out: &mut [f32],
));

#[cfg(test)]
mod tests {
    use super::*;
    use crate::address::Unbounded;

    #[test]
    fn cos_f32_is_within_1e_6() {
        let mut worst = 0.0f64;
        for i in -2_000_000..=2_000_000 {
            let x = i as f32 * 1e-4; // |x| up to 200 radians
            worst = worst.max((cos_f32(x) as f64 - (x as f64).cos()).abs());
            worst = worst.max((sin_f32(x) as f64 - ((x - std::f32::consts::FRAC_PI_2) as f64).cos()).abs());
        }
        assert!(worst < 1e-6, "{worst}");
    }

    #[test]
    fn exp_f32_is_within_2e_7() {
        let mut worst = 0.0f64;
        for i in -870_000..=880_000 {
            let x = i as f32 * 1e-4;
            let want = (x as f64).exp();
            worst = worst.max((exp_f32(x) as f64 - want).abs() / want);
        }
        assert!(worst < 2e-7, "{worst}");
        assert_eq!(exp_f32(0.0), 1.0);
        assert!(exp_f32(-1000.0) > 0.0 && exp_f32(1000.0).is_finite());
    }

    /// The rows' lane loops equal per-pixel `eval` bit for bit at every SIMD level: cells
    /// narrower and wider than a run, rows starting anywhere in a cell, anisotropic and
    /// isotropic, unbounded and on the Wang map.
    #[test]
    fn fill_rows_equals_per_pixel_evaluation_at_every_level() {
        use crate::address::{MapColors, Wang};
        use crate::tiling::WeiLayout;
        let map = Wang::new(MapColors::new(WeiLayout::new(2).unwrap()), 6, 2, Reach::Cells { cells: 1 }).unwrap();
        fn check<A: Address2>(g: &GaborNoise, a: &A, x0: i64, width: usize, y: i64) {
            let grid = Grid { x0, y0: y, width, cell: g.cell };
            let rows = 3;
            let mut slow = vec![0.0; width * rows];
            crate::noise::fill_rows_per_pixel(g, a, &grid, y, &mut slow);
            for level in crate::simd::available() {
                let mut fast = vec![0.0; width * rows];
                g.fill_rows_at(level, a, &grid, y, &mut fast);
                for (k, (f, s)) in fast.iter().zip(&slow).enumerate() {
                    assert_eq!(f.to_bits(), s.to_bits(), "{level:?} cell {} x0 {x0} pixel {k}", g.cell);
                }
            }
        }
        for isotropic in [false, true] {
            let p = GaborParams { isotropic, impulses: 20.0, ..GaborParams::default() };
            for (x0, width, cell, y) in
                [(0, 96, 8, 0), (-13, 70, 16, 5), (3, 5, 16, -9), (-40, 200, 100, 17), (7, 1, 3, 2)]
            {
                let g = GaborNoise::new(&p, 5, map.key_extent(), cell, 1).unwrap();
                check(&g, &Unbounded, x0, width, y);
                check(&g, &map, x0, width, y);
            }
        }
    }

    #[test]
    fn morton_interleaves_bits() {
        assert_eq!(morton(0, 0), 0);
        assert_eq!(morton(1, 0), 1);
        assert_eq!(morton(0, 1), 2);
        assert_eq!(morton(3, 0), 5);
        assert_eq!(morton(0xffff, 0xffff), u32::MAX);
        // 16 bits per axis: period 65536, negative keys wrap.
        assert_eq!(morton(-1i32 as u32, 5), morton(0xffff, 5));
        assert_eq!(morton(70000, 3), morton(70000 - 65536, 3));
    }

    #[test]
    fn lcg_is_the_reference_step() {
        let mut r = Lcg(1);
        assert_eq!(r.uniform(), 3039177861.0 / 4294967296.0);
        let x2 = 3039177861u32.wrapping_mul(3039177861);
        assert_eq!(r.uniform(), x2 as f64 / 4294967296.0);
    }

    #[test]
    fn poisson_counts_have_the_mean() {
        let g = GaborNoise::new(&GaborParams::default(), 3, None, 16, 1).unwrap();
        let mut total = 0u64;
        let n = 20000;
        for i in 0..n {
            g.impulses([i % 200, i / 200], |_| total += 1);
        }
        let mean = total as f64 / n as f64;
        let want = 64.0 / PI;
        assert!((mean - want).abs() < 0.1, "{mean} vs {want}");
    }

    #[test]
    fn radius_and_a_are_consistent() {
        assert!((radius_for(0.05) - 19.5302).abs() < 1e-3);
        assert!((radius_for(a_for_cell(16.0)) - 16.0).abs() < 1e-12);
        let g = GaborNoise::new(&GaborParams::default(), 0, None, 16, 1).unwrap();
        // pi a^2 r^2 = -ln 0.05: the envelope is 5 % at the radius.
        assert!((g.env as f64 + ENVELOPE_CUTOFF.ln()).abs() < 1e-6);
    }

    #[test]
    fn explicit_a_must_fit_the_cell() {
        let p = GaborParams { a: Some(0.05), ..GaborParams::default() };
        let e = GaborNoise::new(&p, 0, None, 16, 1).unwrap_err().to_string();
        assert!(e.contains("19.53") && e.contains("cell size 20") && e.contains("w_t = n_c * w_c * K^2"), "{e}");
        // The suggested a round-trips to the cell size.
        let a = a_for_cell(16.0);
        let p = GaborParams { a: Some(a), ..GaborParams::default() };
        let g = GaborNoise::new(&p, 0, None, 16, 1).unwrap();
        let d = GaborNoise::new(&GaborParams::default(), 0, None, 16, 1).unwrap();
        assert_eq!(g.env, d.env);
        // Octaves scale a with the cell: octave 2 of cell 16 is cell 4, zoom 4.
        assert!(GaborNoise::new(&p, 0, None, 4, 4).is_ok());
        assert!(GaborNoise::new(&p, 0, None, 4, 2).is_err());
    }

    #[test]
    fn refuses_aliasing_keys() {
        let p = GaborParams::default();
        assert!(GaborNoise::new(&p, 0, Some(65536), 8, 1).is_ok());
        let e = GaborNoise::new(&p, 0, Some(65537), 8, 1).unwrap_err().to_string();
        assert!(e.contains("65536"), "{e}");
    }

    #[test]
    fn kernel_is_truncated_at_the_radius() {
        // A lone impulse at a cell's centre: its contribution vanishes one cell unit away.
        let g = GaborNoise::new(&GaborParams::default(), 0, None, 16, 1).unwrap();
        let imp = Impulse { x: 0.5, y: 0.5, weight: 1.0, fx: g.freq[0], fy: g.freq[1] };
        assert_eq!(g.kernel(&imp, 0.5, 0.5), 1.0);
        assert_eq!(g.kernel(&imp, 1.5, 0.5), 0.0);
        let near = g.kernel(&imp, 0.5, 1.4999);
        assert!(near.abs() <= 0.0501, "{near}");
    }

    #[test]
    fn values_are_deterministic_and_vary() {
        let g = GaborNoise::new(&GaborParams::default(), 5, None, 16, 1).unwrap();
        let a = g.eval(&Unbounded, [3, -4], [0.25, 0.75]);
        assert_eq!(a, g.eval(&Unbounded, [3, -4], [0.25, 0.75]));
        assert_ne!(a, g.eval(&Unbounded, [4, -4], [0.25, 0.75]));
    }
}
