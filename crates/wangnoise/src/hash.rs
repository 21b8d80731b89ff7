//! Integer hashes shared by tile mappings and noise functions.
//!
//! Everything here is 32-bit unsigned arithmetic (wrapping), so that a shader computes the same
//! bits. The only 64-bit code is [`SplitMix64`], used on the CPU to build permutation tables.

/// pcg3d of Jarzynski & Olano (2020), "Hash Functions for GPU Rendering".
#[inline]
pub fn pcg3d(v: [u32; 3]) -> [u32; 3] {
    let mut x = v[0].wrapping_mul(1664525).wrapping_add(1013904223);
    let mut y = v[1].wrapping_mul(1664525).wrapping_add(1013904223);
    let mut z = v[2].wrapping_mul(1664525).wrapping_add(1013904223);
    x = x.wrapping_add(y.wrapping_mul(z));
    y = y.wrapping_add(z.wrapping_mul(x));
    z = z.wrapping_add(x.wrapping_mul(y));
    x ^= x >> 16;
    y ^= y >> 16;
    z ^= z >> 16;
    x = x.wrapping_add(y.wrapping_mul(z));
    y = y.wrapping_add(z.wrapping_mul(x));
    z = z.wrapping_add(x.wrapping_mul(y));
    [x, y, z]
}

/// pcg4d of Jarzynski & Olano (2020): the 3D tile mapping hashes `(x, y, z, seed)` with it.
#[inline]
pub fn pcg4d(v: [u32; 4]) -> [u32; 4] {
    let [mut x, mut y, mut z, mut w] = v.map(|c| c.wrapping_mul(1664525).wrapping_add(1013904223));
    x = x.wrapping_add(y.wrapping_mul(w));
    y = y.wrapping_add(z.wrapping_mul(x));
    z = z.wrapping_add(x.wrapping_mul(y));
    w = w.wrapping_add(y.wrapping_mul(z));
    [x, y, z, w] = [x ^ x >> 16, y ^ y >> 16, z ^ z >> 16, w ^ w >> 16];
    x = x.wrapping_add(y.wrapping_mul(w));
    y = y.wrapping_add(z.wrapping_mul(x));
    z = z.wrapping_add(x.wrapping_mul(y));
    w = w.wrapping_add(y.wrapping_mul(z));
    [x, y, z, w]
}

/// pcg2d of Jarzynski & Olano (2020).
#[inline]
pub fn pcg2d(v: [u32; 2]) -> [u32; 2] {
    let mut x = v[0].wrapping_mul(1664525).wrapping_add(1013904223);
    let mut y = v[1].wrapping_mul(1664525).wrapping_add(1013904223);
    x = x.wrapping_add(y.wrapping_mul(1664525));
    y = y.wrapping_add(x.wrapping_mul(1664525));
    x ^= x >> 16;
    y ^= y >> 16;
    x = x.wrapping_add(y.wrapping_mul(1664525));
    y = y.wrapping_add(x.wrapping_mul(1664525));
    x ^= x >> 16;
    y ^= y >> 16;
    [x, y]
}

/// The lattice hash of `perlin-hash`: each coordinate times a large odd constant, xor'd with
/// the mixed seed, then MurmurHash3's 32-bit finalizer. Table-free and cheap (3 to 4 multiplies),
/// so a shader needs nothing bound; 2D noise hashes `(x, y, 0)`. Period 2^32 on every axis.
#[inline]
pub fn lattice_hash(x: i32, y: i32, z: i32, seed: u32) -> u32 {
    let mut h = (x as u32).wrapping_mul(0x8da6_b343)
        ^ (y as u32).wrapping_mul(0xd816_3841)
        ^ (z as u32).wrapping_mul(0xcb1a_b31f)
        ^ seed;
    h ^= h >> 16;
    h = h.wrapping_mul(0x85eb_ca6b);
    h ^= h >> 13;
    h = h.wrapping_mul(0xc2b2_ae35);
    h ^ (h >> 16)
}

/// Full-avalanche mixer for user seeds: a constant added (so that seed 0 does not stay 0), then
/// MurmurHash3's 32-bit finalizer (xor-shift, multiply, twice, then xor-shift). Every output bit depends on every input bit, so neighbouring seeds
/// (0, 1, 2...) give unrelated values. A bijection of `u32`: distinct seeds stay distinct.
/// Every hash that takes a user seed takes it through this first; a seed entering a hash as a
/// plain offset made small seeds of Olano's noise striped (docs/design.md, "Seeds").
#[inline]
pub fn mix_seed(seed: u32) -> u32 {
    let mut h = seed.wrapping_add(0x9e37_79b9);
    h ^= h >> 16;
    h = h.wrapping_mul(0x85eb_ca6b);
    h ^= h >> 13;
    h = h.wrapping_mul(0xc2b2_ae35);
    h ^ (h >> 16)
}

/// One step of Blum Blum Shub, `x^2 mod m`, for `m < 2^16` so the square fits in 32 bits.
#[inline]
pub fn bbs(x: u32, m: u32) -> u32 {
    let r = x % m;
    (r * r) % m
}

/// Non-negative remainder of a signed integer, the way a shader writes `((x % m) + m) % m`.
#[inline]
pub fn wrap(x: i32, m: u32) -> u32 {
    x.rem_euclid(m as i32) as u32
}

/// Euclidean division by a fixed positive divisor without a division instruction (which costs
/// tens of cycles and does not vectorize): a truncated reciprocal estimate, within one of the
/// quotient, then one exact integer correction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Divisor {
    d: i32,
    inv: f64,
}

impl Divisor {
    /// `d` in `1..=i32::MAX`.
    pub fn new(d: u32) -> Self {
        assert!(d >= 1 && d <= i32::MAX as u32, "divisor {d} out of range");
        Divisor { d: d as i32, inv: 1.0 / d as f64 }
    }

    /// `(v.div_euclid(d), v.rem_euclid(d))`.
    #[inline(always)]
    pub fn div_rem(self, v: i32) -> (i32, i32) {
        // |v / d| <= 2^31 and the product's relative error is below 2^-52, so the estimate
        // converts exactly and lies within one of the floor of the quotient.
        // SAFETY: the value, truncated toward zero, lies in [-2^31, 2^31).
        let t = unsafe { (v as f64 * self.inv).to_int_unchecked::<i32>() };
        let l = v.wrapping_sub(t.wrapping_mul(self.d));
        if l < 0 {
            (t - 1, l + self.d)
        } else if l >= self.d {
            (t + 1, l - self.d)
        } else {
            (t, l)
        }
    }
}

const MD5_S: [u32; 64] = [
    7, 12, 17, 22, 7, 12, 17, 22, 7, 12, 17, 22, 7, 12, 17, 22, 5, 9, 14, 20, 5, 9, 14, 20, 5, 9, 14, 20, 5, 9, 14, 20,
    4, 11, 16, 23, 4, 11, 16, 23, 4, 11, 16, 23, 4, 11, 16, 23, 6, 10, 15, 21, 6, 10, 15, 21, 6, 10, 15, 21, 6, 10, 15,
    21,
];

/// `floor(2^32 * |sin(i + 1)|)`, RFC 1321's table.
const MD5_K: [u32; 64] = [
    0xd76aa478, 0xe8c7b756, 0x242070db, 0xc1bdceee, 0xf57c0faf, 0x4787c62a, 0xa8304613, 0xfd469501, 0x698098d8,
    0x8b44f7af, 0xffff5bb1, 0x895cd7be, 0x6b901122, 0xfd987193, 0xa679438e, 0x49b40821, 0xf61e2562, 0xc040b340,
    0x265e5a51, 0xe9b6c7aa, 0xd62f105d, 0x02441453, 0xd8a1e681, 0xe7d3fbc8, 0x21e1cde6, 0xc33707d6, 0xf4d50d87,
    0x455a14ed, 0xa9e3e905, 0xfcefa3f8, 0x676f02d9, 0x8d2a4c8a, 0xfffa3942, 0x8771f681, 0x6d9d6122, 0xfde5380c,
    0xa4beea44, 0x4bdecfa9, 0xf6bb4b60, 0xbebfbc70, 0x289b7ec6, 0xeaa127fa, 0xd4ef3085, 0x04881d05, 0xd9d4d039,
    0xe6db99e5, 0x1fa27cf8, 0xc4ac5665, 0xf4292244, 0x432aff97, 0xab9423a7, 0xfc93a039, 0x655b59c3, 0x8f0ccc92,
    0xffeff47d, 0x85845dd1, 0x6fa87e4f, 0xfe2ce6e0, 0xa3014314, 0x4e0811a1, 0xf7537e82, 0xbd3af235, 0x2ad7d2bb,
    0xeb86d391,
];

/// MD5 (RFC 1321) of a 16-byte message given as four little-endian words, as Tzeng & Wei (2008)
/// use it on the GPU. Returns the digest as four little-endian words.
pub fn md5_words(msg: [u32; 4]) -> [u32; 4] {
    // One padded block: the message, the 0x80 terminator, zeros, the bit length (128).
    let mut m = [0u32; 16];
    m[..4].copy_from_slice(&msg);
    m[4] = 0x80;
    m[14] = 128;
    let (a0, b0, c0, d0) = (0x67452301u32, 0xefcdab89u32, 0x98badcfeu32, 0x10325476u32);
    let (mut a, mut b, mut c, mut d) = (a0, b0, c0, d0);
    for i in 0..64 {
        let (f, g) = match i / 16 {
            0 => ((b & c) | (!b & d), i),
            1 => ((d & b) | (!d & c), (5 * i + 1) % 16),
            2 => (b ^ c ^ d, (3 * i + 5) % 16),
            _ => (c ^ (b | !d), (7 * i) % 16),
        };
        let f = f.wrapping_add(a).wrapping_add(MD5_K[i]).wrapping_add(m[g]);
        a = d;
        d = c;
        c = b;
        b = b.wrapping_add(f.rotate_left(MD5_S[i]));
    }
    [a0.wrapping_add(a), b0.wrapping_add(b), c0.wrapping_add(c), d0.wrapping_add(d)]
}

/// SplitMix64: a small, well-mixed sequential generator for building tables from a seed.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// The generator started from `seed`.
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next value of the sequence, uniform over all `u64`.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e3779b97f4a7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d049bb133111eb);
        z ^ (z >> 31)
    }

    /// Uniform integer in `0..n` (Lemire's multiply-shift; bias below 2^-32 for small n).
    pub fn below(&mut self, n: u32) -> u32 {
        ((self.next_u64() >> 32) * n as u64 >> 32) as u32
    }
}

/// A seeded random permutation of `0..n` (Fisher-Yates). `stream` separates tables that share
/// a seed.
pub fn permutation(n: u32, seed: u32, stream: u32) -> Vec<u32> {
    let mut rng = SplitMix64::new(((stream as u64) << 32 | seed as u64) ^ 0x5741_4e47_4e4f_4953);
    let mut p: Vec<u32> = (0..n).collect();
    for i in (1..n as usize).rev() {
        let j = rng.below(i as u32 + 1) as usize;
        p.swap(i, j);
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use md5::{Digest, Md5};

    #[test]
    fn md5_matches_reference_crate() {
        let mut rng = SplitMix64::new(1);
        for _ in 0..2000 {
            let msg = [rng.next_u64() as u32, rng.next_u64() as u32, 7, rng.next_u64() as u32];
            let bytes: Vec<u8> = msg.iter().flat_map(|w| w.to_le_bytes()).collect();
            let want = Md5::digest(&bytes);
            let got: Vec<u8> = md5_words(msg).iter().flat_map(|w| w.to_le_bytes()).collect();
            assert_eq!(got.as_slice(), want.as_slice());
        }
    }

    #[test]
    fn pcg3d_known_values() {
        // Computed by hand from the published definition for the zero vector: v = 1013904223 each,
        // then the two mixing rounds.
        let c = 1013904223u32;
        let mut x = c;
        let mut y = c;
        let mut z = c;
        x = x.wrapping_add(y.wrapping_mul(z));
        y = y.wrapping_add(z.wrapping_mul(x));
        z = z.wrapping_add(x.wrapping_mul(y));
        let (x1, y1, z1) = (x ^ (x >> 16), y ^ (y >> 16), z ^ (z >> 16));
        let x2 = x1.wrapping_add(y1.wrapping_mul(z1));
        assert_eq!(pcg3d([0, 0, 0])[0], x2);
        assert_ne!(pcg3d([1, 0, 0]), pcg3d([0, 1, 0]));
    }

    #[test]
    fn permutation_is_a_permutation_and_seeded() {
        let p = permutation(300, 5, 0);
        let mut s = p.clone();
        s.sort();
        assert_eq!(s, (0..300).collect::<Vec<_>>());
        assert_eq!(p, permutation(300, 5, 0));
        assert_ne!(p, permutation(300, 6, 0));
        assert_ne!(p, permutation(300, 5, 1));
    }

    #[test]
    fn divisor_is_euclidean_division() {
        let mut rng = SplitMix64::new(2);
        let mut values: Vec<i32> = vec![0, 1, -1, i32::MIN, i32::MAX, i32::MIN + 1, i32::MAX - 1];
        values.extend((0..20000).map(|_| rng.next_u64() as i32));
        values.extend((0..20000).map(|_| (rng.next_u64() as i32) >> rng.below(31)));
        for d in [1u32, 2, 3, 7, 16, 81, 256, 1000, 65536, 1 << 20, 12345677, i32::MAX as u32] {
            let div = Divisor::new(d);
            for &v in &values {
                // Multiples of d and their neighbours are where a reciprocal goes wrong.
                for v in
                    [v, v.wrapping_sub(v.rem_euclid(d as i32)), v.wrapping_sub(v.rem_euclid(d as i32)).wrapping_sub(1)]
                {
                    assert_eq!(div.div_rem(v), (v.div_euclid(d as i32), v.rem_euclid(d as i32)), "{v} / {d}");
                }
            }
        }
    }

    #[test]
    fn mix_seed_avalanches() {
        // Flipping any one input bit flips each output bit with probability about 1/2.
        let mut rng = SplitMix64::new(3);
        let mut flips = [[0u32; 32]; 32];
        let n = 4000;
        for _ in 0..n {
            let s = rng.next_u64() as u32;
            for (i, row) in flips.iter_mut().enumerate() {
                let d = mix_seed(s) ^ mix_seed(s ^ (1 << i));
                for (j, f) in row.iter_mut().enumerate() {
                    *f += d >> j & 1;
                }
            }
        }
        for row in &flips {
            for &f in row {
                let p = f as f64 / n as f64;
                assert!((p - 0.5).abs() < 0.05, "flip probability {p}");
            }
        }
        // Small seeds spread over the whole range: each quarter holds a fair share of 0..64.
        let mut quarters = [0; 4];
        for s in 0..64 {
            quarters[(mix_seed(s) >> 30) as usize] += 1;
        }
        assert!(quarters.iter().all(|&q| (6..=26).contains(&q)), "{quarters:?}");
        assert_ne!(mix_seed(0), 0);
    }

    #[test]
    fn wrap_is_euclidean() {
        assert_eq!(wrap(-1, 201), 200);
        assert_eq!(wrap(201, 201), 0);
        assert_eq!(bbs(wrap(-3, 201), 201), bbs(3, 201));
    }
}
