//! The Perlin family of lattice gradient noise, one implementation with three hashes:
//! improved Perlin noise (Perlin 2002: quintic fade, his 16 gradients, his permutation table or
//! a seeded one), Perlin noise with Kensler's xor hash (Kensler, Knoll & Shirley 2008: one
//! permutation per axis, combined by xor) and Olano's modified noise (Olano 2005: the Blum Blum
//! Shub step `x^2 mod M` as the hash, here in integer arithmetic), and `perlin-hash`: improved
//! Perlin noise with a table-free arithmetic hash ([`lattice_hash`]) and 16 gradients a shader
//! builds from four constants, so that a GPU needs nothing bound.
//!
//! 2D noise is the `z = 0` slice of the 3D noise (the same value up to float rounding: the 2D
//! interpolation is factored for a regular grid), the usual way Perlin's 2002 noise is used in
//! the plane.

use super::circle_gradients;
use super::{eval_coords_in_stages, Coordinate, Coordinates, Coords, Grid, Noise2, Noise3, Octave, Points};
use crate::address::BatchKeys;
use crate::address::{Address2, Address3, Reach};
use crate::error::{Error, Param, Result};
use crate::hash::{bbs, lattice_hash, mix_seed, permutation, wrap};
use std::ops::{Add, Mul, Sub};

mod points;
mod rows;

use points::{
    arith_gradients, arith_tiles, arith_unbounded, arith_unbounded_coords, interpolate_points, perm_gradients,
    xor_gradients, CORNERS,
};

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

/// Which gradients 2D noise of the Perlin family uses. 3D noise always uses Perlin's cube set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Gradients2 {
    /// 256 directions evenly spread, at angles `(2k + 1) pi / 256` (none along an axis), of
    /// length `sqrt(2)` like the cube set's 2D diagonals (so values stay within [-1, 1]), in an
    /// order drawn from the seed; the hash's low 8 bits (Olano: `256 h / m`) pick one. Measured
    /// (tests/quality.rs): 16 directions in angle order left Kensler's xor hash, whose rows are
    /// xor-translates of one pattern, with streaks, and Perlin's hash more seed-to-seed spread of
    /// the axis/diagonal power ratio than 256 in a seeded order. The default for 2D noise.
    #[default]
    Isotropic,
    /// The `z = 0` slice of Perlin's 12 cube-edge directions ([`GRADIENTS`]): 10 of the 16
    /// entries point along an axis, so maps show horizontal and vertical bars. 2D noise with
    /// these is exactly the `z = 0` slice of his 3D noise.
    Cube,
}

impl Gradients2 {
    /// The table, as x and y components: Perlin's 16 entries, or 256 evenly spread directions in
    /// the order drawn from `seed`.
    fn table(self, seed: u32) -> [Vec<f32>; 2] {
        let t: Vec<[f32; 2]> = match self {
            Gradients2::Cube => GRADIENTS.iter().map(|g| [g[0], g[1]]).collect(),
            Gradients2::Isotropic => circle_gradients(permutation(256, seed, 14), std::f64::consts::SQRT_2),
        };
        [t.iter().map(|g| g[0]).collect(), t.iter().map(|g| g[1]).collect()]
    }
}

/// `perlin-hash`'s gradients are 16 directions at angles `(2k + 1) pi / 16`, of length `sqrt(2)`
/// (as the isotropic set), built from these four constants, `sqrt(2) cos((2j + 1) pi / 16)` for
/// `j` = 0 to 3, by reflections: the hash's top 4 bits pick the first-octant direction (bit 0:
/// `pi / 16` or `3 pi / 16`), a swap of x and y (bit 1: the reflection across the diagonal) and
/// the signs of x (bit 2) and y (bit 3). The shader does the same with two selects a component
/// and a sign-bit xor (`shaders/perlin.wgsl`, `wn_hash_gradient`), so CPU and GPU gradients are
/// the same bits.
pub const HASH_GRADIENT_COS: [f32; 4] = [1.3870399, 1.17587554, 0.785694957, 0.27589938];

/// `perlin-hash`'s gradient for the hash's top 4 bits `k`.
#[inline]
pub fn hash_gradient(k: u32) -> [f32; 2] {
    let c = HASH_GRADIENT_COS;
    let (a, b) = if k & 1 != 0 { (c[1], c[2]) } else { (c[0], c[3]) };
    let (x, y) = if k & 2 != 0 { (b, a) } else { (a, b) };
    [f32::from_bits(x.to_bits() ^ (k & 4) << 29), f32::from_bits(y.to_bits() ^ (k & 8) << 28)]
}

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

impl PerlinTable {
    /// The 2D gradients used when none are named: Perlin's own (cube) with his table, so that
    /// `--table reference` reproduces his noise in 2D too; isotropic otherwise.
    pub fn default_gradients(self) -> Gradients2 {
        match self {
            PerlinTable::Reference => Gradients2::Cube,
            PerlinTable::Seeded => Gradients2::Isotropic,
        }
    }
}

/// The integer hash from a lattice key to a gradient index.
#[derive(Debug, Clone)]
pub enum LatticeHash {
    /// `P[(P[(P[x] + y) & m] + z) & m]` (Perlin).
    Perm {
        /// The permutation table, a power of two long.
        p: Vec<u32>,
        /// Its length minus 1.
        mask: u32,
    },
    /// `Px[x] ^ Py[y] ^ Pz[z]` (Kensler et al.).
    Xor {
        /// The x axis's permutation.
        px: Vec<u32>,
        /// The y axis's permutation.
        py: Vec<u32>,
        /// The z axis's permutation.
        pz: Vec<u32>,
        /// Their length (a power of two) minus 1.
        mask: u32,
    },
    /// `bbs(bbs(bbs(z + o) + y + o) + x + o)` with `bbs(t) = t^2 mod m` (Olano). The gradient
    /// index is taken from the top of the range, `16 h / m`, as Olano resolves `fract(h / m)`:
    /// the low bits of a square follow a short period.
    Bbs {
        /// The modulus `m`.
        m: u32,
        /// Added at each step, from the seed (`seed % m`).
        offset: u32,
    },
    /// [`lattice_hash`] of the key and the mixed seed (`perlin-hash`): arithmetic only; the
    /// gradient index is the hash's top bits.
    Arith {
        /// The mixed seed.
        seed: u32,
    },
}

impl LatticeHash {
    /// The hash of lattice key `(x, y, z)` (2D noise uses `z = 0`), before it picks a gradient.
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
            LatticeHash::Arith { seed } => lattice_hash(x, y, z, *seed),
        }
    }

    /// The key range per axis within which keys never alias (the arithmetic hash: 2^32,
    /// reported as `u32::MAX`).
    pub fn period(&self) -> u32 {
        match self {
            LatticeHash::Perm { mask, .. } | LatticeHash::Xor { mask, .. } => mask + 1,
            LatticeHash::Bbs { m, .. } => *m,
            LatticeHash::Arith { .. } => u32::MAX,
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
            format!("a permutation table covers at most {MAX_TABLE} lattice points per axis; use fewer colors or cells per tile"),
        ));
    }
    Ok(need.next_power_of_two())
}

/// Lattice gradient noise (the Perlin family).
#[derive(Debug, Clone)]
pub struct GradientNoise {
    hash: LatticeHash,
    /// The 2D gradient table as x and y components (16 or 256 entries, [`Gradients2`]).
    grad2: [Vec<f32>; 2],
    /// Perlin's hash only: `P[P[t] & m] & 15`, the gradient index a key reaches once its
    /// second lookup lands at `t`; merges two table lookups into one for batches of points.
    last_lookups: Vec<u32>,
}

/// Default modulus of the integer Olano hash: 251 * 239, a Blum integer (both primes are
/// 3 mod 4) whose square fits in 32 bits.
pub const OLANO_MODULUS: u32 = 59989;

impl GradientNoise {
    /// Improved Perlin noise. `key_extent` is the key range of the addressing it will be used
    /// with (`Address2::key_extent`): keys must not alias through the table's period.
    pub fn perlin(table: PerlinTable, gradients: Gradients2, seed: u32, key_extent: Option<u32>) -> Result<Self> {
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
        let m = size - 1;
        let grad2 = gradients.table(seed);
        let g = grad2[0].len() as u32 - 1;
        let last_lookups = (0..size as usize).map(|t| p[(p[t] & m) as usize] & g).collect();
        Ok(GradientNoise { hash: LatticeHash::Perm { p, mask: m }, grad2, last_lookups })
    }

    /// Perlin noise with Kensler's xor hash: three independent seeded permutations.
    pub fn kensler_xor(gradients: Gradients2, seed: u32, key_extent: Option<u32>) -> Result<Self> {
        let size = table_size(key_extent)?;
        Ok(GradientNoise {
            hash: LatticeHash::Xor {
                px: permutation(size, seed, 11),
                py: permutation(size, seed, 12),
                pz: permutation(size, seed, 13),
                mask: size - 1,
            },
            grad2: gradients.table(seed),
            last_lookups: Vec::new(),
        })
    }

    /// Olano's modified noise: the BBS hash with modulus `m`; the seed sets the offset. The
    /// offset keeps inputs away from 0, where `t^2 mod m` does not wrap and so does not mix.
    pub fn olano(gradients: Gradients2, seed: u32, modulus: u32, key_extent: Option<u32>) -> Result<Self> {
        if !(2..=65535).contains(&modulus) {
            return Err(Error::param(
                Param::OlanoModulus,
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
        Ok(GradientNoise {
            hash: LatticeHash::Bbs { m: modulus, offset: seed % modulus },
            grad2: gradients.table(seed),
            last_lookups: Vec::new(),
        })
    }

    /// Improved Perlin noise with the arithmetic hash (`perlin-hash`): no table, any key range.
    pub fn perlin_hash(seed: u32) -> Self {
        let g: Vec<[f32; 2]> = (0..16).map(hash_gradient).collect();
        GradientNoise {
            hash: LatticeHash::Arith { seed: mix_seed(seed) },
            grad2: [g.iter().map(|g| g[0]).collect(), g.iter().map(|g| g[1]).collect()],
            last_lookups: Vec::new(),
        }
    }

    /// The lattice hash (shaders read its tables from the blob).
    pub fn hash(&self) -> &LatticeHash {
        &self.hash
    }

    /// The 2D gradient table, x components and y components (shaders read it from the blob).
    pub fn gradient_table(&self) -> &[Vec<f32>; 2] {
        &self.grad2
    }

    /// Index into the gradient tables ([`GRADIENTS`], `Gradients2::table`) of a lattice key.
    #[inline]
    pub fn gradient_index(&self, x: i32, y: i32, z: i32) -> usize {
        self.index_into(x, y, z, 16)
    }

    /// Index of a lattice key into a table of `n` entries (a power of two at most 256).
    #[inline]
    fn index_into(&self, x: i32, y: i32, z: i32, n: u32) -> usize {
        let h = self.hash.hash3(x, y, z);
        match self.hash {
            LatticeHash::Bbs { m, .. } => (h * n / m) as usize,
            // The finalizer's top bits are its best mixed.
            LatticeHash::Arith { .. } => (h >> (32 - n.trailing_zeros())) as usize,
            _ => (h & (n - 1)) as usize,
        }
    }

    /// The 2D gradient at a lattice key.
    #[inline]
    pub fn gradient2(&self, key: [i32; 2]) -> [f32; 2] {
        let h = self.index_into(key[0], key[1], 0, self.grad2[0].len() as u32);
        [self.grad2[0][h], self.grad2[1][h]]
    }

    /// [`GradientNoise::gradient2`] at every key `(kx[k], ky[k])` into `gx`, `gy` (resized),
    /// by the vectorised table lookups of its hash.
    pub(crate) fn gradients_many(&self, kx: &[i32], ky: &[i32], gx: &mut Vec<f32>, gy: &mut Vec<f32>) {
        let m = kx.len();
        gx.resize(m, 0.0);
        gy.resize(m, 0.0);
        let level = crate::simd::level();
        match &self.hash {
            LatticeHash::Perm { p, mask } => {
                perm_gradients(level, [p, &self.last_lookups], *mask, &self.grad2, kx, ky, gx, gy)
            }
            LatticeHash::Xor { px, py, pz, mask } => {
                xor_gradients(level, [px, py], pz[0], *mask, &self.grad2, kx, ky, gx, gy)
            }
            LatticeHash::Arith { seed } => arith_gradients(level, *seed, kx, ky, gx, gy),
            LatticeHash::Bbs { .. } => {
                for k in 0..m {
                    [gx[k], gy[k]] = self.gradient2([kx[k], ky[k]]);
                }
            }
        }
    }

    /// 3D evaluation in any float type: f64 with the reference table reproduces Perlin's Java
    /// reference bit for bit.
    pub fn eval3_real<T: Real, A: Address3>(&self, addr: &A, cell: [i32; 3], f: [T; 3]) -> T {
        eval3_with_gradients(&self.corner_gradients3(addr, cell), f)
    }

    /// The gradients at the 8 corners of lattice cell `cell`, corner `(di, dj, dk)` at
    /// `di + 2 dj + 4 dk`: what a row of voxels in one cell shares ([`eval3_with_gradients`]).
    #[inline]
    pub fn corner_gradients3<A: Address3>(&self, addr: &A, cell: [i32; 3]) -> [[f32; 3]; 8] {
        std::array::from_fn(|c| {
            let (di, dj, dk) = ((c & 1) as i32, (c >> 1 & 1) as i32, (c >> 2) as i32);
            self.gradient3(addr, [cell[0] + di, cell[1] + dj, cell[2] + dk])
        })
    }

    /// The corner gradients of the cell after the one of `g` along x: its low-x corners are
    /// `g`'s high-x ones, so only 4 keys are computed.
    #[inline]
    pub fn next_corner_gradients3<A: Address3>(&self, addr: &A, g: &[[f32; 3]; 8], cell: [i32; 3]) -> [[f32; 3]; 8] {
        std::array::from_fn(|c| {
            if c & 1 == 0 {
                g[c + 1]
            } else {
                self.gradient3(addr, [cell[0] + 1, cell[1] + (c >> 1 & 1) as i32, cell[2] + (c >> 2) as i32])
            }
        })
    }

    /// The 3D gradient at lattice point `p` under `addr`.
    #[inline]
    fn gradient3<A: Address3>(&self, addr: &A, p: [i32; 3]) -> [f32; 3] {
        let k = addr.key(p[0], p[1], p[2]);
        GRADIENTS[self.gradient_index(k[0], k[1], k[2])]
    }
}

/// Improved noise at offset `f` in a cell whose corner gradients are `g` (from
/// [`GradientNoise::corner_gradients3`]): [`GradientNoise::eval3_real`]'s arithmetic, so a value
/// from cached gradients is bit-identical to one evaluated directly.
#[inline]
pub fn eval3_with_gradients<T: Real>(g: &[[f32; 3]; 8], f: [T; 3]) -> T {
    let [x, y, z] = f;
    let one = T::from(1.0);
    let (x1, y1, z1) = (x - one, y - one, z - one);
    let d = |c: usize, px: T, py: T, pz: T| (T::from(g[c][0]) * px + T::from(g[c][1]) * py) + T::from(g[c][2]) * pz;
    let (u, v, w) = (fade(x), fade(y), fade(z));
    lerp(
        w,
        lerp(v, lerp(u, d(0, x, y, z), d(1, x1, y, z)), lerp(u, d(2, x, y1, z), d(3, x1, y1, z))),
        lerp(v, lerp(u, d(4, x, y, z1), d(5, x1, y, z1)), lerp(u, d(6, x, y1, z1), d(7, x1, y1, z1))),
    )
}

/// Perlin's reference implementation: improved noise at `(x, y, z)` with his table, in f64.
pub fn perlin_reference(x: f64, y: f64, z: f64) -> f64 {
    let noise = GradientNoise::perlin(PerlinTable::Reference, Gradients2::Cube, 0, None).expect("reference table");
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

/// The interpolation of four corner gradients `g = [g00, g10, g01, g11]` at offset `(x, y)` with
/// fades `(u, v)`, factored for a regular grid: [`column_terms`] depends on the column only and
/// [`combine_rows`] finishes with the row. The per-pixel and the precomputed paths both call
/// these two, so they perform the same float operations and give identical values.
#[inline]
fn interpolate(g: [[f32; 2]; 4], x: f32, y: f32, u: f32, v: f32) -> f32 {
    let [gx, gy] = split_gradients(g);
    combine_rows(column_terms(gx, gy, x, u), y, v)
}

#[inline(always)]
fn split_gradients(g: [[f32; 2]; 4]) -> [[f32; 4]; 2] {
    [[g[0][0], g[1][0], g[2][0], g[3][0]], [g[0][1], g[1][1], g[2][1], g[3][1]]]
}

/// Bilinear Perlin interpolation as a function of `y` along one column: with
/// `n00 = g00.(x, y)`, `n10 = g10.(x-1, y)`, `n01 = g01.(x, y-1)`, `n11 = g11.(x-1, y-1)`,
/// the bottom edge `lerp(u, n00, n10) = pb + qb y` and the top edge `lerp(u, n01, n11) = pt + qt y`.
/// Returns `[pb, qb, pt - pb, qt - qb]`.
#[inline(always)]
fn column_terms(gx: [f32; 4], gy: [f32; 4], x: f32, u: f32) -> [f32; 4] {
    let x1 = x - 1.0;
    let (b0, b1) = (gx[0] * x, gx[1] * x1);
    let (t0, t1) = (gx[2] * x - gy[2], gx[3] * x1 - gy[3]);
    let pb = b0 + u * (b1 - b0);
    let qb = gy[0] + u * (gy[1] - gy[0]);
    let pt = t0 + u * (t1 - t0);
    let qt = gy[2] + u * (gy[3] - gy[2]);
    [pb, qb, pt - pb, qt - qb]
}

/// `lerp(v, bottom, top)` at row offset `y` from [`column_terms`].
#[inline(always)]
fn combine_rows(c: [f32; 4], y: f32, v: f32) -> f32 {
    (c[0] + c[1] * y) + v * (c[2] + c[3] * y)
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

    /// The regular grid's structure: gradients are looked up once per lattice point of the block,
    /// the four column terms once per column and lattice row, and each pixel is then two products
    /// and three sums (`combine_rows`) in a loop over the row that vectorizes at full width.
    fn fill_rows<A: Address2>(&self, addr: &A, grid: &Grid, y: i64, out: &mut [f32]) {
        self.rows_on_grid(addr, grid, y, out, None)
    }

    /// Keys of all four corners of every point at once, gradients by vectorized table lookups
    /// (gathers), then `interpolate` across points; unbounded `perlin-hash` in one fused pass.
    fn eval_many<A: Address2>(&self, addr: &A, p: &Points, out: &mut [f32]) {
        if let LatticeHash::Arith { seed } = self.hash {
            let level = crate::simd::level();
            if A::IDENTITY {
                return arith_unbounded(level, seed, &p.cx, &p.cy, &p.fx, &p.fy, out);
            }
            if addr.with_tiles(&p.cx, &p.cy, &CORNERS, |t| arith_tiles(level, seed, t, &p.fx, &p.fy, out)) {
                return;
            }
        }
        thread_local!(static SCRATCH: std::cell::RefCell<(BatchKeys, Vec<f32>, Vec<f32>)> = Default::default());
        SCRATCH.with_borrow_mut(|(keys, gx, gy)| {
            addr.keys_around(&p.cx, &p.cy, &CORNERS, keys);
            self.gradients_many(&keys.x, &keys.y, gx, gy);
            interpolate_points(crate::simd::level(), &p.fx, &p.fy, gx, gy, out);
        });
    }

    /// Unbounded `perlin-hash` splits, checks and evaluates the coordinates in one pass; the
    /// rest in stages.
    fn eval_coords<A: Address2, C: Coordinate>(
        &self,
        addr: &A,
        c: Coords<C>,
        points: &mut Points,
        out: &mut [f32],
    ) -> bool {
        if let (true, LatticeHash::Arith { seed }) = (A::IDENTITY, &self.hash) {
            let (level, mut within) = (crate::simd::level(), true);
            let (w, limit) = (c.cell, c.limit);
            match (C::slice(c.xs), C::slice(c.ys)) {
                (Coordinates::F64(xs), Coordinates::F64(ys)) => {
                    arith_unbounded_coords(level, *seed, xs, ys, w, limit, out, &mut within)
                }
                (Coordinates::F32(xs), Coordinates::F32(ys)) => {
                    arith_unbounded_coords(level, *seed, xs, ys, w, limit, out, &mut within)
                }
                _ => unreachable!("xs and ys are of one type"),
            }
            return within;
        }
        eval_coords_in_stages(self, addr, c, points, out)
    }

    /// Adds the octave in the pixel loop itself: no scratch image, no second pass.
    fn add_octave_rows<A: Address2>(
        &self,
        addr: &A,
        grid: &Grid,
        y: i64,
        out: &mut [f32],
        _: &mut [f32],
        step: Octave,
    ) {
        self.rows_on_grid(addr, grid, y, out, Some(step))
    }
}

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
        for g in [Gradients2::Isotropic, Gradients2::Cube] {
            let n = GradientNoise::perlin(PerlinTable::Seeded, g, 3, None).unwrap();
            let mut rng = SplitMix64::new(2);
            for _ in 0..20000 {
                let c = [rng.below(1000) as i32 - 500, rng.below(1000) as i32 - 500];
                assert_eq!(n.eval(&Unbounded, c, [0.0, 0.0]), 0.0);
                let f =
                    [(rng.below(1 << 20) as f32) / (1 << 20) as f32, (rng.below(1 << 20) as f32) / (1 << 20) as f32];
                let v = n.eval(&Unbounded, c, f);
                assert!(v.abs() <= 1.0001, "{v}");
            }
        }
    }

    #[test]
    fn two_d_is_the_z0_slice_of_three_d() {
        let mut rng = SplitMix64::new(9);
        for noise in [
            GradientNoise::perlin(PerlinTable::Reference, Gradients2::Cube, 0, None).unwrap(),
            GradientNoise::kensler_xor(Gradients2::Cube, 4, None).unwrap(),
            GradientNoise::olano(Gradients2::Cube, 4, OLANO_MODULUS, None).unwrap(),
        ] {
            for _ in 0..5000 {
                let c = [rng.below(600) as i32 - 300, rng.below(600) as i32 - 300];
                let f = [rng.below(1000) as f32 / 1000.0, rng.below(1000) as f32 / 1000.0];
                let a = noise.eval(&Unbounded, c, f);
                let b = noise.eval3(&Unbounded, [c[0], c[1], 0], [f[0], f[1], 0.0]);
                // The 2D interpolation is factored for the grid (column terms, then rows): the
                // same value up to float rounding.
                assert!((a - b).abs() <= 1e-6, "{a} vs {b}");
            }
        }
    }

    #[test]
    fn hash_periods_are_what_they_say() {
        let n = GradientNoise::kensler_xor(Gradients2::Isotropic, 1, Some(300)).unwrap();
        assert_eq!(n.hash().period(), 512);
        let p = n.hash().period() as i32;
        for (x, y) in [(3, 5), (-7, 100), (511, 2)] {
            assert_eq!(n.hash().hash3(x, y, 0), n.hash().hash3(x + p, y - p, 0));
        }
        // The arithmetic hash has no period below 2^32 and takes any key range.
        let a = GradientNoise::perlin_hash(1);
        assert_eq!(a.hash().period(), u32::MAX);
        assert_ne!(a.hash().hash3(3, 5, 0), a.hash().hash3(3 + 512, 5, 0));
        let e = GradientNoise::perlin(PerlinTable::Reference, Gradients2::Cube, 0, Some(512)).unwrap_err().to_string();
        assert!(e.contains("512") && e.contains("256"), "{e}");
        assert!(GradientNoise::olano(Gradients2::Isotropic, 0, 61, Some(62)).is_err());
    }

    #[test]
    fn isotropic_gradients_are_evenly_spread_at_the_cube_diagonals_length() {
        let angles = |t: &[Vec<f32>; 2]| -> Vec<f64> {
            let mut a: Vec<f64> = (0..t[0].len())
                .map(|h| {
                    let (x, y) = (t[0][h] as f64, t[1][h] as f64);
                    assert!(((x * x + y * y).sqrt() - 2f64.sqrt()).abs() < 1e-6, "length of entry {h}");
                    y.atan2(x).rem_euclid(std::f64::consts::TAU)
                })
                .collect();
            a.sort_by(f64::total_cmp);
            a
        };
        let t = Gradients2::Isotropic.table(7);
        for (k, a) in angles(&t).iter().enumerate() {
            assert!((a - (2 * k + 1) as f64 * std::f64::consts::PI / 256.0).abs() < 1e-6);
        }
        // In a seeded order, the same for every hash.
        for n in [
            GradientNoise::perlin(PerlinTable::Seeded, Gradients2::Isotropic, 1, None).unwrap(),
            GradientNoise::kensler_xor(Gradients2::Isotropic, 1, None).unwrap(),
            GradientNoise::olano(Gradients2::Isotropic, 1, OLANO_MODULUS, None).unwrap(),
        ] {
            assert_eq!(n.grad2, Gradients2::Isotropic.table(1));
        }
        assert_ne!(Gradients2::Isotropic.table(1), Gradients2::Isotropic.table(2));
        // perlin-hash's 16: every angle (2k + 1) pi / 16 once, from constants that are
        // sqrt(2) cos((2j + 1) pi / 16) rounded to f32.
        for (j, c) in HASH_GRADIENT_COS.iter().enumerate() {
            assert_eq!(*c, (2f64.sqrt() * ((2 * j + 1) as f64 * std::f64::consts::PI / 16.0).cos()) as f32);
        }
        let h = GradientNoise::perlin_hash(3).grad2;
        for (k, a) in angles(&h).iter().enumerate() {
            assert!((a - (2 * k + 1) as f64 * std::f64::consts::PI / 16.0).abs() < 1e-6, "angle {k}: {a}");
        }
        // The cube set's 2D part: 10 of 16 entries along an axis (what made the bars).
        let cube = Gradients2::Cube.table(0);
        assert_eq!((0..16).filter(|&h| cube[0][h] == 0.0 || cube[1][h] == 0.0).count(), 10);
    }

    /// The batch path at every SIMD level equals `eval` bit for bit, for each hash.
    #[test]
    fn eval_many_equals_eval_at_every_simd_level() {
        let mut rng = SplitMix64::new(21);
        let n = 333;
        let p = Points {
            cx: (0..n).map(|_| rng.below(4000) as i32 - 2000).collect(),
            cy: (0..n).map(|_| rng.below(4000) as i32 - 2000).collect(),
            fx: (0..n).map(|_| rng.below(1 << 24) as f32 / (1 << 24) as f32).collect(),
            fy: (0..n).map(|_| rng.below(1 << 24) as f32 / (1 << 24) as f32).collect(),
        };
        for noise in [
            GradientNoise::perlin(PerlinTable::Seeded, Gradients2::Isotropic, 3, Some(1 << 12)).unwrap(),
            GradientNoise::perlin(PerlinTable::Seeded, Gradients2::Cube, 3, Some(1 << 12)).unwrap(),
            GradientNoise::perlin(PerlinTable::Reference, Gradients2::Cube, 0, None).unwrap(),
            GradientNoise::kensler_xor(Gradients2::Isotropic, 4, None).unwrap(),
            GradientNoise::kensler_xor(Gradients2::Cube, 4, None).unwrap(),
            GradientNoise::olano(Gradients2::Isotropic, 4, OLANO_MODULUS, None).unwrap(),
            GradientNoise::perlin_hash(4),
        ] {
            let mut got = vec![0.0; n];
            noise.eval_many(&Unbounded, &p, &mut got);
            for k in 0..n {
                let want = noise.eval(&Unbounded, [p.cx[k], p.cy[k]], [p.fx[k], p.fy[k]]);
                assert_eq!(got[k].to_bits(), want.to_bits(), "{:?}", noise.hash());
            }
            // The kernels themselves at each level.
            let mut keys = BatchKeys::default();
            Unbounded.keys_around(&p.cx, &p.cy, &CORNERS, &mut keys);
            let (mut gx, mut gy) = (vec![0.0; 4 * n], vec![0.0; 4 * n]);
            for level in crate::simd::available() {
                match noise.hash() {
                    LatticeHash::Perm { p, mask } => perm_gradients(
                        level,
                        [p, &noise.last_lookups],
                        *mask,
                        &noise.grad2,
                        &keys.x,
                        &keys.y,
                        &mut gx,
                        &mut gy,
                    ),
                    LatticeHash::Xor { px, py, pz, mask } => {
                        xor_gradients(level, [px, py], pz[0], *mask, &noise.grad2, &keys.x, &keys.y, &mut gx, &mut gy)
                    }
                    LatticeHash::Arith { seed } => arith_gradients(level, *seed, &keys.x, &keys.y, &mut gx, &mut gy),
                    LatticeHash::Bbs { .. } => continue,
                }
                let mut out = vec![0.0; n];
                interpolate_points(level, &p.fx, &p.fy, &gx, &gy, &mut out);
                assert!(out.iter().zip(&got).all(|(a, b)| a.to_bits() == b.to_bits()), "{level:?}");
                if let LatticeHash::Arith { seed } = noise.hash() {
                    // The fused unbounded kernel (what eval_many took above).
                    arith_unbounded(level, *seed, &p.cx, &p.cy, &p.fx, &p.fy, &mut out);
                    assert!(out.iter().zip(&got).all(|(a, b)| a.to_bits() == b.to_bits()), "fused {level:?}");
                }
            }
        }
    }

    /// The fused `perlin-hash` kernels at every SIMD level equal `eval` bit for bit: from f64
    /// and f32 coordinates (unbounded, cell sizes with and without an exact inverse, the check's
    /// answer), and over Wang tiles (map and plane, several bands and tile sizes).
    #[test]
    fn fused_perlin_hash_kernels_equal_eval_at_every_simd_level() {
        use crate::address::{MapColors, PlaneColors, Wang};
        use crate::noise::split_coord;
        use crate::tiling::{MappingSpec, TileMapping, WeiLayout};
        let mut rng = SplitMix64::new(33);
        let noise = GradientNoise::perlin_hash(6);
        let LatticeHash::Arith { seed } = *noise.hash() else { unreachable!() };
        let n = 517;
        let mut xs: Vec<f64> =
            (0..n).map(|_| (rng.next_u64() as i64 as f64) / 2f64.powi(rng.below(56) as i32 + 8)).collect();
        xs[..12].copy_from_slice(&[
            0.0,
            -0.0,
            31.999999999999996,
            -1e-300,
            1e9,
            -1e9,
            -1e-45,
            1e-45,
            -1e-40,
            -1e-46,
            -0.25,
            -1e-20,
        ]);
        let ys: Vec<f64> = (0..n).map(|_| rng.below(1 << 20) as f64 / 7.0 - 70000.0).collect();
        let (xs32, ys32): (Vec<f32>, Vec<f32>) =
            (xs.iter().map(|&v| v as f32).collect(), ys.iter().map(|&v| v as f32).collect());
        for w in [1.0, 3.0, 32.0, 100.0] {
            let want = |x: f64, y: f64| {
                let ((cx, fx), (cy, fy)) = (split_coord(x, w), split_coord(y, w));
                noise.eval(&Unbounded, [cx, cy], [fx, fy])
            };
            for level in crate::simd::available() {
                let (mut out, mut within) = (vec![0.0; n], false);
                arith_unbounded_coords(level, seed, &xs, &ys, w, f64::INFINITY, &mut out, &mut within);
                assert!(within);
                for k in 0..n {
                    assert_eq!(
                        out[k].to_bits(),
                        want(xs[k], ys[k]).to_bits(),
                        "{level:?} w {w} ({}, {})",
                        xs[k],
                        ys[k]
                    );
                }
                arith_unbounded_coords(level, seed, &xs32, &ys32, w, f64::INFINITY, &mut out, &mut within);
                assert!(within);
                for k in 0..n {
                    let (x, y) = (xs32[k] as f64, ys32[k] as f64);
                    assert_eq!(out[k].to_bits(), want(x, y).to_bits(), "f32 {level:?} w {w} ({x}, {y})");
                }
                // The check: within the largest |coordinate|, not below it, not with a NaN.
                let most = xs.iter().chain(&ys).fold(0.0f64, |m, v| m.max(v.abs()));
                arith_unbounded_coords(level, seed, &xs, &ys, w, most, &mut out, &mut within);
                assert!(within);
                arith_unbounded_coords(level, seed, &xs, &ys, w, most * 0.999, &mut out, &mut within);
                assert!(!within);
                let mut nan = ys.clone();
                nan[n - 1] = f64::NAN;
                arith_unbounded_coords(level, seed, &xs, &nan, w, f64::INFINITY, &mut out, &mut within);
                assert!(!within, "{level:?}");
            }
        }
        // Over Wang tiles.
        let p = Points {
            cx: (0..n).map(|_| rng.below(400) as i32 - 200).collect(),
            cy: (0..n).map(|_| rng.below(400) as i32 - 200).collect(),
            fx: (0..n).map(|_| rng.below(1 << 24) as f32 / (1 << 24) as f32).collect(),
            fy: (0..n).map(|_| rng.below(1 << 24) as f32 / (1 << 24) as f32).collect(),
        };
        let reach = noise.reach();
        for k in 2..=3 {
            for c in [3u32, 5, 16] {
                for band in reach.min_band()..=(c - 1) / 2 {
                    let m = TileMapping::new(&MappingSpec::Pcg, k, 9).unwrap();
                    let plane = Wang::new(PlaneColors::new(m), c, band, reach).unwrap();
                    let map = Wang::new(MapColors::new(WeiLayout::new(k).unwrap()), c, band, reach).unwrap();
                    for level in crate::simd::available() {
                        let mut out = vec![0.0; n];
                        assert!(plane.with_tiles(&p.cx, &p.cy, &CORNERS, |t| arith_tiles(
                            level, seed, t, &p.fx, &p.fy, &mut out
                        )));
                        for q in 0..n {
                            let want = noise.eval(&plane, [p.cx[q], p.cy[q]], [p.fx[q], p.fy[q]]);
                            assert_eq!(out[q].to_bits(), want.to_bits(), "plane {level:?} K {k} c {c} band {band}");
                        }
                        assert!(map.with_tiles(&p.cx, &p.cy, &CORNERS, |t| arith_tiles(
                            level, seed, t, &p.fx, &p.fy, &mut out
                        )));
                        for q in 0..n {
                            let want = noise.eval(&map, [p.cx[q], p.cy[q]], [p.fx[q], p.fy[q]]);
                            assert_eq!(out[q].to_bits(), want.to_bits(), "map {level:?} K {k} c {c} band {band}");
                        }
                    }
                    // What eval_many takes.
                    let mut got = vec![0.0; n];
                    noise.eval_many(&plane, &p, &mut got);
                    for q in 0..n {
                        let want = noise.eval(&plane, [p.cx[q], p.cy[q]], [p.fx[q], p.fy[q]]);
                        assert_eq!(got[q].to_bits(), want.to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn periodic_addressing_repeats() {
        let n = GradientNoise::perlin(PerlinTable::Seeded, Gradients2::Isotropic, 5, Some(12)).unwrap();
        let a = Periodic::new(12).unwrap();
        for i in -20..20 {
            assert_eq!(n.eval(&a, [i, 3], [0.3, 0.7]), n.eval(&a, [i + 12, 3 - 24], [0.3, 0.7]));
        }
    }
}
