//! The Perlin family of lattice gradient noise, one implementation with three hashes:
//! improved Perlin noise (Perlin 2002: quintic fade, his 16 gradients, his permutation table or
//! a seeded one), Perlin noise with Kensler's xor hash (Kensler, Knoll & Shirley 2008: one
//! permutation per axis, combined by xor) and Olano's modified noise (Olano 2005: the Blum Blum
//! Shub step `x^2 mod M` as the hash, here in integer arithmetic).
//!
//! 2D noise is the `z = 0` slice of the 3D noise (bit for bit, up to the sign of zero), the
//! usual way Perlin's 2002 noise is used in the plane.

use super::{split_pixel, Grid, Noise2, Noise3};
use crate::address::{Address2, Address3, Reach};
use crate::error::{Error, Result};
use crate::hash::{bbs, permutation, wrap};
use std::ops::{Add, Mul, Sub};

/// Perlin's reference permutation (Perlin 2002, "Improving Noise").
pub const PERLIN_PERMUTATION: [u8; 256] = [
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69, 142, 8, 99, 37, 240,
    21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219, 203, 117, 35, 11, 32, 57, 177, 33, 88,
    237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175, 74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83,
    111, 229, 122, 60, 211, 133, 230, 220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216,
    80, 73, 209, 76, 132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173, 186,
    3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206, 59, 227, 47, 16, 58, 17,
    182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163, 70, 221, 153, 101, 155, 167, 43, 172, 9, 129,
    22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232, 178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238,
    210, 144, 12, 191, 179, 162, 241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157, 184,
    84, 204, 176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141, 128, 195,
    78, 66, 215, 61, 156, 180,
];

/// Perlin's 2002 gradient rule as vectors: `hash & 15` picks one of the 12 cube-edge directions
/// (the last four repeat four of them). `(gx*x + gy*y) + gz*z` equals his `grad(hash, x, y, z)`
/// exactly, since every component is -1, 0 or 1.
pub const GRADIENTS: [[f32; 3]; 16] = [
    [1., 1., 0.],
    [-1., 1., 0.],
    [1., -1., 0.],
    [-1., -1., 0.],
    [1., 0., 1.],
    [-1., 0., 1.],
    [1., 0., -1.],
    [-1., 0., -1.],
    [0., 1., 1.],
    [0., -1., 1.],
    [0., 1., -1.],
    [0., -1., -1.],
    [1., 1., 0.],
    [0., -1., 1.],
    [-1., 1., 0.],
    [0., -1., -1.],
];

/// Largest seeded permutation table (the hash period grows with the key range it must cover).
pub const MAX_TABLE: u32 = 1 << 20;

/// Which permutation improved Perlin noise uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PerlinTable {
    /// Perlin's own 256 entries: reproduces his reference implementation; period 256.
    Reference,
    /// A permutation drawn from the seed, as large as the key range needs (at least 256).
    Seeded,
}

/// The integer hash from a lattice key to a gradient index.
#[derive(Debug, Clone)]
pub enum LatticeHash {
    /// `P[(P[(P[x] + y) & m] + z) & m]` (Perlin).
    Perm { p: Vec<u32>, mask: u32 },
    /// `Px[x] ^ Py[y] ^ Pz[z]` (Kensler et al.).
    Xor { px: Vec<u32>, py: Vec<u32>, pz: Vec<u32>, mask: u32 },
    /// `bbs(bbs(bbs(z + o) + y + o) + x + o)` with `bbs(t) = t^2 mod m` (Olano). The gradient
    /// index is taken from the top of the range, `16 h / m`, as Olano resolves `fract(h / m)`:
    /// the low bits of a square follow a short period.
    Bbs { m: u32, offset: u32 },
}

impl LatticeHash {
    #[inline]
    pub fn hash3(&self, x: i32, y: i32, z: i32) -> u32 {
        match self {
            LatticeHash::Perm { p, mask } => {
                let m = *mask;
                let a = p[(x as u32 & m) as usize];
                let b = p[(a.wrapping_add(y as u32) & m) as usize];
                p[(b.wrapping_add(z as u32) & m) as usize]
            }
            LatticeHash::Xor { px, py, pz, mask } => {
                let m = *mask;
                px[(x as u32 & m) as usize] ^ py[(y as u32 & m) as usize] ^ pz[(z as u32 & m) as usize]
            }
            LatticeHash::Bbs { m, offset } => {
                let (m, o) = (*m, *offset);
                let a = bbs((wrap(z, m) + o) % m, m);
                let b = bbs((a + wrap(y, m) + o) % m, m);
                bbs((b + wrap(x, m) + o) % m, m)
            }
        }
    }

    /// The key range per axis within which keys never alias.
    pub fn period(&self) -> u32 {
        match self {
            LatticeHash::Perm { mask, .. } | LatticeHash::Xor { mask, .. } => mask + 1,
            LatticeHash::Bbs { m, .. } => *m,
        }
    }
}

/// Table size covering a key range: a power of two, at least 256.
fn table_size(extent: Option<u32>) -> Result<u32> {
    let need = extent.unwrap_or(256).max(256);
    if need > MAX_TABLE {
        return Err(Error::invalid(
            "key range",
            need,
            format!("a permutation table covers at most {MAX_TABLE} lattice points per axis; use fewer colours or cells per tile"),
        ));
    }
    Ok(need.next_power_of_two())
}

/// Lattice gradient noise (the Perlin family).
#[derive(Debug, Clone)]
pub struct GradientNoise {
    hash: LatticeHash,
}

/// Default modulus of the integer Olano hash: 251 * 239, a Blum integer (both primes are
/// 3 mod 4) whose square fits in 32 bits.
pub const OLANO_MODULUS: u32 = 59989;

impl GradientNoise {
    /// Improved Perlin noise. `key_extent` is the key range of the addressing it will be used
    /// with (`Address2::key_extent`): keys must not alias through the table's period.
    pub fn perlin(table: PerlinTable, seed: u32, key_extent: Option<u32>) -> Result<Self> {
        let (p, size) = match table {
            PerlinTable::Reference => {
                if let Some(e) = key_extent.filter(|&e| e > 256) {
                    return Err(Error::invalid(
                        "key range",
                        e,
                        "Perlin's reference table repeats every 256 lattice points; this addressing needs more, so use a seeded table",
                    ));
                }
                (PERLIN_PERMUTATION.iter().map(|&v| v as u32).collect(), 256)
            }
            PerlinTable::Seeded => {
                let size = table_size(key_extent)?;
                (permutation(size, seed, 1), size)
            }
        };
        Ok(GradientNoise { hash: LatticeHash::Perm { p, mask: size - 1 } })
    }

    /// Perlin noise with Kensler's xor hash: three independent seeded permutations.
    pub fn kensler_xor(seed: u32, key_extent: Option<u32>) -> Result<Self> {
        let size = table_size(key_extent)?;
        Ok(GradientNoise {
            hash: LatticeHash::Xor {
                px: permutation(size, seed, 11),
                py: permutation(size, seed, 12),
                pz: permutation(size, seed, 13),
                mask: size - 1,
            },
        })
    }

    /// Olano's modified noise: the BBS hash with modulus `m`; the seed sets the offset. The
    /// offset keeps inputs away from 0, where `t^2 mod m` does not wrap and so does not mix.
    pub fn olano(seed: u32, modulus: u32, key_extent: Option<u32>) -> Result<Self> {
        if !(2..=65535).contains(&modulus) {
            return Err(Error::invalid(
                "olano modulus",
                modulus,
                "accepted: 2..=65535 (its square must fit in 32 bits)",
            ));
        }
        if let Some(e) = key_extent.filter(|&e| e > modulus) {
            return Err(Error::invalid(
                "key range",
                e,
                format!("Olano's hash repeats every {modulus} lattice points (its modulus); use a larger modulus"),
            ));
        }
        Ok(GradientNoise { hash: LatticeHash::Bbs { m: modulus, offset: seed % modulus } })
    }

    pub fn hash(&self) -> &LatticeHash {
        &self.hash
    }

    /// Index into [`GRADIENTS`] of a lattice key.
    #[inline]
    pub fn gradient_index(&self, x: i32, y: i32, z: i32) -> usize {
        let h = self.hash.hash3(x, y, z);
        match self.hash {
            LatticeHash::Bbs { m, .. } => (h * 16 / m) as usize,
            _ => (h & 15) as usize,
        }
    }

    /// The 2D gradient at a lattice key.
    #[inline]
    pub fn gradient2(&self, key: [i32; 2]) -> [f32; 2] {
        let g = GRADIENTS[self.gradient_index(key[0], key[1], 0)];
        [g[0], g[1]]
    }

    /// 3D evaluation in any float type: f64 with the reference table reproduces Perlin's Java
    /// reference bit for bit.
    pub fn eval3_real<T: Real, A: Address3>(&self, addr: &A, cell: [i32; 3], f: [T; 3]) -> T {
        let [x, y, z] = f;
        let one = T::from(1.0);
        let (x1, y1, z1) = (x - one, y - one, z - one);
        let g = |di: i32, dj: i32, dk: i32, px: T, py: T, pz: T| {
            let k = addr.key(cell[0] + di, cell[1] + dj, cell[2] + dk);
            let gv = GRADIENTS[self.gradient_index(k[0], k[1], k[2])];
            (T::from(gv[0]) * px + T::from(gv[1]) * py) + T::from(gv[2]) * pz
        };
        let (u, v, w) = (fade(x), fade(y), fade(z));
        lerp(
            w,
            lerp(
                v,
                lerp(u, g(0, 0, 0, x, y, z), g(1, 0, 0, x1, y, z)),
                lerp(u, g(0, 1, 0, x, y1, z), g(1, 1, 0, x1, y1, z)),
            ),
            lerp(
                v,
                lerp(u, g(0, 0, 1, x, y, z1), g(1, 0, 1, x1, y, z1)),
                lerp(u, g(0, 1, 1, x, y1, z1), g(1, 1, 1, x1, y1, z1)),
            ),
        )
    }
}

/// Perlin's reference implementation: improved noise at `(x, y, z)` with his table, in f64.
pub fn perlin_reference(x: f64, y: f64, z: f64) -> f64 {
    let noise = GradientNoise::perlin(PerlinTable::Reference, 0, None).expect("reference table");
    let (fx, fy, fz) = (x.floor(), y.floor(), z.floor());
    noise.eval3_real(&crate::address::Unbounded, [fx as i32, fy as i32, fz as i32], [x - fx, y - fy, z - fz])
}

/// The arithmetic the noise needs, so one implementation serves f32 and f64.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + From<f32> {}
impl Real for f32 {}
impl Real for f64 {}

/// Perlin's quintic fade `6t^5 - 15t^4 + 10t^3`, in his operation order.
#[inline]
pub fn fade<T: Real>(t: T) -> T {
    t * t * t * (t * (t * T::from(6.0) - T::from(15.0)) + T::from(10.0))
}

#[inline]
fn lerp<T: Real>(t: T, a: T, b: T) -> T {
    a + t * (b - a)
}

/// The interpolation of four corner gradients; shared by the per-pixel and the precomputed
/// paths so that both perform the same float operations.
#[inline]
fn interpolate(g: [[f32; 2]; 4], x: f32, y: f32, u: f32, v: f32) -> f32 {
    let (x1, y1) = (x - 1.0, y - 1.0);
    let n00 = g[0][0] * x + g[0][1] * y;
    let n10 = g[1][0] * x1 + g[1][1] * y;
    let n01 = g[2][0] * x + g[2][1] * y1;
    let n11 = g[3][0] * x1 + g[3][1] * y1;
    lerp(v, lerp(u, n00, n10), lerp(u, n01, n11))
}

impl Noise2 for GradientNoise {
    fn reach(&self) -> Reach {
        Reach::Lattice { rows: 0 }
    }

    #[inline]
    fn eval<A: Address2>(&self, addr: &A, cell: [i32; 2], frac: [f32; 2]) -> f32 {
        let [i, j] = cell;
        let g = [
            self.gradient2(addr.key(i, j)),
            self.gradient2(addr.key(i + 1, j)),
            self.gradient2(addr.key(i, j + 1)),
            self.gradient2(addr.key(i + 1, j + 1)),
        ];
        interpolate(g, frac[0], frac[1], fade(frac[0]), fade(frac[1]))
    }

    /// Precomputes the lattice gradients under the rows and the per-column offsets and fades,
    /// then interpolates cell run by cell run: the addressing and the hash run once per lattice
    /// point, not four times per pixel, and the inner loop over a run vectorizes.
    fn fill_rows<A: Address2>(&self, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
        let rows = out.len() / grid.width;
        if rows == 0 {
            return;
        }
        let cols = Columns::new(grid);
        let cx0 = cols.cells[0];
        let lw = (cols.cells[grid.width - 1] - cx0 + 2) as usize;
        let cy0 = split_pixel(y, grid.cell).0;
        let cy1 = split_pixel(y + rows as i64 - 1, grid.cell).0;
        let lh = (cy1 - cy0 + 2) as usize;
        let mut lattice = Vec::with_capacity(lw * lh);
        for j in 0..lh as i32 {
            for i in 0..lw as i32 {
                lattice.push(self.gradient2(addr.key(cx0 + i, cy0 + j)));
            }
        }
        let level = crate::simd::level();
        for (r, row) in out.chunks_mut(grid.width).enumerate() {
            let (cy, fy) = split_pixel(y + r as i64, grid.cell);
            let v = fade(fy);
            let base = (cy - cy0) as usize * lw;
            for &(cx, start, end) in &cols.runs {
                let at = base + (cx - cx0) as usize;
                let g = [lattice[at], lattice[at + 1], lattice[at + lw], lattice[at + lw + 1]];
                let (fx, fx1, u) = (&cols.fx[start..end], &cols.fx1[start..end], &cols.u[start..end]);
                interpolate_run(level, &mut row[start..end], g, fx, fx1, u, fy, v);
            }
        }
    }
}

/// Per-column facts of a regular grid: cell index, offset, offset - 1, fade; and the runs of
/// columns that share a cell.
struct Columns {
    cells: Vec<i32>,
    fx: Vec<f32>,
    fx1: Vec<f32>,
    u: Vec<f32>,
    runs: Vec<(i32, usize, usize)>,
}

impl Columns {
    fn new(grid: &Grid) -> Self {
        let mut c = Columns { cells: vec![], fx: vec![], fx1: vec![], u: vec![], runs: vec![] };
        for i in 0..grid.width {
            let (cx, fx) = split_pixel(grid.x0 + i as i64, grid.cell);
            c.cells.push(cx);
            c.fx.push(fx);
            c.fx1.push(fx - 1.0);
            c.u.push(fade(fx));
            match c.runs.last_mut() {
                Some(run) if run.0 == cx => run.2 = i + 1,
                _ => c.runs.push((cx, i, i + 1)),
            }
        }
        c
    }
}

/// [`interpolate`] over a run of pixels in one cell and one row, with the row's terms hoisted:
/// the same float operations in the same order, so the results are identical.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn interpolate_run_kernel(out: &mut [f32], g: [[f32; 2]; 4], fx: &[f32], fx1: &[f32], u: &[f32], fy: f32, v: f32) {
    let y1 = fy - 1.0;
    let (c00, c10, c01, c11) = (g[0][1] * fy, g[1][1] * fy, g[2][1] * y1, g[3][1] * y1);
    let (a00, a10, a01, a11) = (g[0][0], g[1][0], g[2][0], g[3][0]);
    for (((o, &x), &x1), &u) in out.iter_mut().zip(fx).zip(fx1).zip(u) {
        let n00 = a00 * x + c00;
        let n10 = a10 * x1 + c10;
        let n01 = a01 * x + c01;
        let n11 = a11 * x1 + c11;
        let a = n00 + u * (n10 - n00);
        let b = n01 + u * (n11 - n01);
        *o = a + v * (b - a);
    }
}

crate::multiversion!(fn interpolate_run => interpolate_run_kernel(
    out: &mut [f32], g: [[f32; 2]; 4], fx: &[f32], fx1: &[f32], u: &[f32], fy: f32, v: f32,
));

impl Noise3 for GradientNoise {
    fn eval3<A: Address3>(&self, addr: &A, cell: [i32; 3], frac: [f32; 3]) -> f32 {
        self.eval3_real(addr, cell, frac)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::address::{Periodic, Unbounded};
    use crate::hash::SplitMix64;

    #[test]
    fn reproduces_perlins_reference_values() {
        // Values printed by Perlin's Java reference ImprovedNoise, as quoted by many ports.
        assert_eq!(perlin_reference(3.14, 42.0, 7.0), 0.13691995878400012);
        assert_eq!(perlin_reference(-4.20, 10.0, 6.0), 0.14208000000000043);
    }

    #[test]
    fn lattice_points_are_zero_and_range_is_bounded() {
        let n = GradientNoise::perlin(PerlinTable::Seeded, 3, None).unwrap();
        let mut rng = SplitMix64::new(2);
        for _ in 0..20000 {
            let c = [rng.below(1000) as i32 - 500, rng.below(1000) as i32 - 500];
            assert_eq!(n.eval(&Unbounded, c, [0.0, 0.0]), 0.0);
            let f = [(rng.below(1 << 20) as f32) / (1 << 20) as f32, (rng.below(1 << 20) as f32) / (1 << 20) as f32];
            let v = n.eval(&Unbounded, c, f);
            assert!(v.abs() <= 1.0001, "{v}");
        }
    }

    #[test]
    fn two_d_is_the_z0_slice_of_three_d() {
        let mut rng = SplitMix64::new(9);
        for noise in [
            GradientNoise::perlin(PerlinTable::Reference, 0, None).unwrap(),
            GradientNoise::kensler_xor(4, None).unwrap(),
            GradientNoise::olano(4, OLANO_MODULUS, None).unwrap(),
        ] {
            for _ in 0..5000 {
                let c = [rng.below(600) as i32 - 300, rng.below(600) as i32 - 300];
                let f = [rng.below(1000) as f32 / 1000.0, rng.below(1000) as f32 / 1000.0];
                let a = noise.eval(&Unbounded, c, f);
                let b = noise.eval3(&Unbounded, [c[0], c[1], 0], [f[0], f[1], 0.0]);
                assert_eq!(a, b);
            }
        }
    }

    #[test]
    fn hash_periods_are_what_they_say() {
        let n = GradientNoise::kensler_xor(1, Some(300)).unwrap();
        assert_eq!(n.hash().period(), 512);
        let p = n.hash().period() as i32;
        for (x, y) in [(3, 5), (-7, 100), (511, 2)] {
            assert_eq!(n.hash().hash3(x, y, 0), n.hash().hash3(x + p, y - p, 0));
        }
        let e = GradientNoise::perlin(PerlinTable::Reference, 0, Some(512)).unwrap_err().to_string();
        assert!(e.contains("512") && e.contains("256"), "{e}");
        assert!(GradientNoise::olano(0, 61, Some(62)).is_err());
    }

    #[test]
    fn every_simd_level_matches_the_per_pixel_path() {
        use crate::noise::{fill_rows_per_pixel, Grid};
        let n = GradientNoise::perlin(PerlinTable::Seeded, 8, None).unwrap();
        let grid = Grid { x0: -37, y0: 0, width: 301, cell: 13 };
        let mut want = vec![0.0; 301 * 3];
        fill_rows_per_pixel(&n, &Unbounded, &grid, 5, &mut want);
        let cols = Columns::new(&grid);
        for level in crate::simd::available() {
            let mut got = vec![0.0; 301 * 3];
            for r in 0..3 {
                let (cy, fy) = split_pixel(5 + r as i64, 13);
                for &(cx, s, e) in &cols.runs {
                    let g = [[cx, cy], [cx + 1, cy], [cx, cy + 1], [cx + 1, cy + 1]].map(|k| n.gradient2(k));
                    let row = &mut got[r * 301..(r + 1) * 301];
                    interpolate_run(
                        level,
                        &mut row[s..e],
                        g,
                        &cols.fx[s..e],
                        &cols.fx1[s..e],
                        &cols.u[s..e],
                        fy,
                        fade(fy),
                    );
                }
            }
            assert!(got == want, "{level:?}");
        }
    }

    #[test]
    fn periodic_addressing_repeats() {
        let n = GradientNoise::perlin(PerlinTable::Seeded, 5, Some(12)).unwrap();
        let a = Periodic::new(12).unwrap();
        for i in -20..20 {
            assert_eq!(n.eval(&a, [i, 3], [0.3, 0.7]), n.eval(&a, [i + 12, 3 - 24], [0.3, 0.7]));
        }
    }
}
