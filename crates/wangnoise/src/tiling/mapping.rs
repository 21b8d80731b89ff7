//! Tile mappings: the edge colors of the infinite plane.
//!
//! `v(tx, ty)` colors the vertical edge at `x = tx*S` beside tile row `ty`; `h(tx, ty)` the
//! horizontal edge at `y = ty*S` above tile column `tx`. Tile `(tx, ty)` has
//! `W = v(tx,ty), E = v(tx+1,ty), N = h(tx,ty), S = h(tx,ty+1)`. All hash mappings use 32-bit
//! unsigned arithmetic only, so shaders reproduce them bit for bit.

use super::layout::{Tile, WeiLayout};
use crate::error::{Error, Result};
use crate::hash::{bbs, md5_words, mix_seed, pcg3d, permutation, wrap, SplitMix64};
use std::fmt;
use std::str::FromStr;
use std::sync::Arc;

/// Which mapping, with its parameters: what a user names on the command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MappingSpec {
    /// Wei 2004: a hash through an `n`-entry permutation table; the pattern repeats every `n` tiles.
    Perm {
        /// Table entries, a multiple of the color count.
        n: u32,
    },
    /// Kirillov 2018 §5: offset the input, apply Blum Blum Shub (`x^2 mod modulus`) twice.
    Bbs {
        /// Added to the coordinates before hashing.
        offset: u32,
        /// The modulus M of `x^2 mod M`, 2 to 65535, coprime to the color count.
        modulus: u32,
    },
    /// MD5 of the edge coordinates and the seed (Tzeng & Wei 2008).
    Md5,
    /// pcg3d of the tile coordinates and the seed (Jarzynski & Olano 2020). The default.
    Pcg,
    /// Cohen et al. 2003 scan-line placement over a stored `width x height` tile torus.
    Stochastic {
        /// Torus width in tiles.
        width: u32,
        /// Torus height in tiles.
        height: u32,
    },
}

/// What the mapping names accept, for messages.
pub const MAPPING_HELP: &str = "accepted: pcg, md5, perm:N (N a multiple of the color count, 2..=65536), \
     bbs[:OFFSET:MODULUS] (modulus 2..=65535), stochastic[:WxH] (each 1..=4096)";

impl Default for MappingSpec {
    fn default() -> Self {
        MappingSpec::Pcg
    }
}

impl fmt::Display for MappingSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MappingSpec::Perm { n } => write!(f, "perm:{n}"),
            MappingSpec::Bbs { offset, modulus } => write!(f, "bbs:{offset}:{modulus}"),
            MappingSpec::Md5 => write!(f, "md5"),
            MappingSpec::Pcg => write!(f, "pcg"),
            MappingSpec::Stochastic { width, height } => write!(f, "stochastic:{width}x{height}"),
        }
    }
}

impl FromStr for MappingSpec {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        let bad = || Error::invalid("tile mapping", format!("'{s}'"), MAPPING_HELP);
        let num = |t: &str| t.parse::<u32>().map_err(|_| bad());
        let parts: Vec<&str> = s.split(':').collect();
        let spec = match parts.as_slice() {
            ["pcg"] => MappingSpec::Pcg,
            ["md5"] => MappingSpec::Md5,
            ["perm", n] => MappingSpec::Perm { n: num(n)? },
            ["perm"] => MappingSpec::Perm { n: 64 },
            ["bbs"] => MappingSpec::Bbs { offset: 3, modulus: 201 },
            ["bbs", o, m] => MappingSpec::Bbs { offset: num(o)?, modulus: num(m)? },
            ["stochastic"] => MappingSpec::Stochastic { width: 256, height: 256 },
            ["stochastic", wh] => {
                let (w, h) = wh.split_once('x').ok_or_else(bad)?;
                MappingSpec::Stochastic { width: num(w)?, height: num(h)? }
            }
            _ => return Err(bad()),
        };
        Ok(spec)
    }
}

/// A tile mapping ready to answer edge-color queries.
#[derive(Debug, Clone)]
pub struct TileMapping {
    k: u32,
    seed: u32,
    kind: Kind,
}

#[derive(Debug, Clone)]
enum Kind {
    Perm { v: Arc<Vec<u32>>, h: Arc<Vec<u32>> },
    Bbs { offset: u32, modulus: u32 },
    Md5,
    Pcg,
    Stochastic { width: u32, height: u32, v: Arc<Vec<u8>>, h: Arc<Vec<u8>> },
}

impl TileMapping {
    /// The mapping `spec` of `colors` edge colors, seeded with `seed`.
    pub fn new(spec: &MappingSpec, colors: u32, seed: u32) -> Result<Self> {
        WeiLayout::new(colors)?;
        let k = colors;
        // Every hash below takes the mixed seed, so that no user seed is special.
        let seed = mix_seed(seed);
        let kind = match *spec {
            MappingSpec::Perm { n } => {
                if !(2..=65536).contains(&n) || n % k != 0 {
                    return Err(Error::invalid(
                        "permutation table size",
                        n,
                        format!("accepted: 2..=65536 and a multiple of the color count {k}, so every color is equally frequent"),
                    ));
                }
                Kind::Perm { v: Arc::new(permutation(n, seed, 101)), h: Arc::new(permutation(n, seed, 102)) }
            }
            MappingSpec::Bbs { offset, modulus } => {
                if !(2..=65535).contains(&modulus) {
                    return Err(Error::invalid(
                        "bbs modulus",
                        modulus,
                        "accepted: 2..=65535 (its square must fit in 32 bits)",
                    ));
                }
                let g = gcd(modulus, k);
                if g != 1 {
                    return Err(Error::invalid(
                        "bbs modulus",
                        modulus,
                        format!("it shares the factor {g} with the color count {k}, so colors would depend only on the coordinates modulo {g}; choose a modulus coprime to {k} (e.g. 209 = 11*19)"),
                    ));
                }
                Kind::Bbs { offset: offset % modulus, modulus }
            }
            MappingSpec::Md5 => Kind::Md5,
            MappingSpec::Pcg => Kind::Pcg,
            MappingSpec::Stochastic { width, height } => {
                if !(1..=4096).contains(&width) || !(1..=4096).contains(&height) {
                    return Err(Error::invalid(
                        "stochastic region",
                        format!("{width}x{height}"),
                        "accepted: width and height 1..=4096 tiles",
                    ));
                }
                let (v, h) = stochastic_scan(width, height, k, seed);
                Kind::Stochastic { width, height, v: Arc::new(v), h: Arc::new(h) }
            }
        };
        Ok(TileMapping { k, seed, kind })
    }

    /// The seed the hashes take: the user seed through [`mix_seed`] (shaders get this one).
    pub fn hash_seed(&self) -> u32 {
        self.seed
    }

    /// The vertical- and horizontal-edge tables of a `perm:N` mapping.
    pub fn perm_tables(&self) -> Option<(&[u32], &[u32])> {
        match &self.kind {
            Kind::Perm { v, h } => Some((v, h)),
            _ => None,
        }
    }

    /// Edge colors `K`.
    pub fn colors(&self) -> u32 {
        self.k
    }

    /// Color of the vertical edge at `x = tx*S` beside tile row `ty`.
    #[inline]
    pub fn v(&self, tx: i32, ty: i32) -> u32 {
        self.edge(tx, ty, 0)
    }

    /// Color of the horizontal edge at `y = ty*S` above tile column `tx`.
    #[inline]
    pub fn h(&self, tx: i32, ty: i32) -> u32 {
        self.edge(tx, ty, 1)
    }

    /// Both edge colors owned by tile `(tx, ty)`: its west `v` and its north `h`.
    #[inline]
    pub fn edges(&self, tx: i32, ty: i32) -> (u32, u32) {
        match &self.kind {
            Kind::Pcg => {
                let o = pcg3d([tx as u32, ty as u32, self.seed]);
                (hash_color(o[0], self.k), hash_color(o[1], self.k))
            }
            _ => (self.edge(tx, ty, 0), self.edge(tx, ty, 1)),
        }
    }

    #[inline]
    fn edge(&self, tx: i32, ty: i32, axis: u32) -> u32 {
        let k = self.k;
        match &self.kind {
            Kind::Pcg => hash_color(pcg3d([tx as u32, ty as u32, self.seed])[axis as usize], k),
            Kind::Md5 => hash_color(md5_words([tx as u32, ty as u32, axis, self.seed])[0], k),
            Kind::Perm { v, h } => {
                // The first lookup runs along the axis across which the tile's two edges of this
                // orientation lie (x for W/E, y for N/S), so a tile's opposite edges come from
                // table entries a varying distance apart, not from neighbouring entries.
                let n = v.len() as u32;
                if axis == 0 {
                    v[((v[wrap(tx, n) as usize] + wrap(ty, n)) % n) as usize] % k
                } else {
                    h[((h[wrap(ty, n) as usize] + wrap(tx, n)) % n) as usize] % k
                }
            }
            Kind::Bbs { offset, modulus } => {
                // Vertical and horizontal edges interleave along x, so one 2D hash serves both.
                let m = *modulus;
                let x = (wrap(tx, m) * 2 + axis + offset + self.seed % m) % m;
                let y = (wrap(ty, m) + offset) % m;
                bbs((bbs(x, m) + y) % m, m) % k
            }
            Kind::Stochastic { width, height, v, h } => {
                let i = (wrap(ty, *height) * width + wrap(tx, *width)) as usize;
                (if axis == 0 { v[i] } else { h[i] }) as u32
            }
        }
    }

    /// Which of `variants` tile variants is laid at `(tx, ty)` ([`crate::tiling::Placement`]):
    /// md5's word for axis 2, or pcg3d's third output at the tile position (reduced modulo the
    /// mapping's period where it has one, so the plane keeps that period). 0 for one variant.
    #[inline]
    pub fn variant(&self, tx: i32, ty: i32, variants: u32) -> u32 {
        if variants <= 1 {
            return 0;
        }
        let h = match (&self.kind, self.period()) {
            (Kind::Md5, _) => md5_words([tx as u32, ty as u32, 2, self.seed])[0],
            (_, Some((px, py))) => {
                pcg3d([(tx as i64).rem_euclid(px as i64) as u32, (ty as i64).rem_euclid(py as i64) as u32, self.seed])
                    [2]
            }
            (_, None) => pcg3d([tx as u32, ty as u32, self.seed])[2],
        };
        hash_color(h, variants)
    }

    /// The tile laid at `(tx, ty)`.
    #[inline]
    pub fn tile(&self, tx: i32, ty: i32) -> Tile {
        let (w, n) = self.edges(tx, ty);
        Tile { w, e: self.v(tx.wrapping_add(1), ty), n, s: self.h(tx, ty.wrapping_add(1)) }
    }

    /// The period of the pattern in tiles along x and y, where it has one below 2^32.
    pub fn period(&self) -> Option<(u64, u64)> {
        match &self.kind {
            Kind::Perm { v, .. } => Some((v.len() as u64, v.len() as u64)),
            Kind::Bbs { modulus, .. } => {
                // x enters as 2*tx mod m: period m for odd m, m/2 for even m.
                let m = *modulus as u64;
                Some((if m % 2 == 1 { m } else { m / 2 }, m))
            }
            Kind::Stochastic { width, height, .. } => Some((*width as u64, *height as u64)),
            Kind::Md5 | Kind::Pcg => None,
        }
    }
}

/// A color from the high 16 bits of a 32-bit hash, by multiply-shift. The low bits of pcg3d
/// are weak (its last step is a multiply-add), so `h % K` would bias the tile frequencies.
#[inline]
pub fn hash_color(h: u32, k: u32) -> u32 {
    ((h >> 16) * k) >> 16
}

/// Cohen et al. 2003: tiles laid in scan-line order, each chosen uniformly among the tiles whose
/// west and north edges match the already placed neighbours. With a complete set that means its
/// east and south colors are free choices, except in the last column and row, which must also
/// match the first (the stored region wraps as a torus, so it tiles the plane).
fn stochastic_scan(width: u32, height: u32, k: u32, seed: u32) -> (Vec<u8>, Vec<u8>) {
    let mut rng = SplitMix64::new(seed as u64 ^ 0x53_54_4f_43_48_41_53_54);
    let n = (width * height) as usize;
    let (mut v, mut h) = (vec![0u8; n], vec![0u8; n]);
    // First column's west edges and first row's north edges: nothing placed yet.
    for y in 0..height {
        v[(y * width) as usize] = rng.below(k) as u8;
    }
    for x in 0..width {
        h[x as usize] = rng.below(k) as u8;
    }
    for y in 0..height {
        for x in 0..width {
            // The tile at (x, y) picks its east and south edges.
            if x + 1 < width {
                v[(y * width + x + 1) as usize] = rng.below(k) as u8;
            }
            if y + 1 < height {
                h[((y + 1) * width + x) as usize] = rng.below(k) as u8;
            }
        }
    }
    (v, h)
}

fn gcd(a: u32, b: u32) -> u32 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_prints() {
        for s in ["pcg", "md5", "perm:32", "bbs:3:201", "stochastic:16x8"] {
            assert_eq!(s.parse::<MappingSpec>().unwrap().to_string(), s);
        }
        assert_eq!("bbs".parse::<MappingSpec>().unwrap(), MappingSpec::Bbs { offset: 3, modulus: 201 });
        let e = "foo:1".parse::<MappingSpec>().unwrap_err().to_string();
        assert!(e.contains("'foo:1'") && e.contains("perm:N"), "{e}");
    }

    #[test]
    fn bbs_modulus_must_be_coprime_to_colors() {
        let e = TileMapping::new(&MappingSpec::Bbs { offset: 3, modulus: 201 }, 3, 0).unwrap_err().to_string();
        assert!(e.contains("201") && e.contains("factor 3"), "{e}");
        assert!(TileMapping::new(&MappingSpec::Bbs { offset: 3, modulus: 201 }, 2, 0).is_ok());
    }

    #[test]
    fn rejects_bad_parameters() {
        let e = TileMapping::new(&MappingSpec::Perm { n: 32 }, 3, 0).unwrap_err().to_string();
        assert!(e.contains("32") && e.contains("multiple"), "{e}");
        assert!(TileMapping::new(&MappingSpec::Bbs { offset: 0, modulus: 70000 }, 2, 0).is_err());
        assert!(TileMapping::new(&MappingSpec::Stochastic { width: 0, height: 3 }, 2, 0).is_err());
    }

    #[test]
    fn edges_agree_with_tile() {
        for spec in ["pcg", "md5", "perm:32", "bbs", "stochastic:7x5"] {
            let m = TileMapping::new(&spec.parse().unwrap(), 2, 9).unwrap();
            for ty in -6..6 {
                for tx in -6..6 {
                    let t = m.tile(tx, ty);
                    assert_eq!(t.w, m.v(tx, ty));
                    assert_eq!(t.n, m.h(tx, ty));
                    assert_eq!(m.tile(tx + 1, ty).w, t.e, "{spec}");
                    assert_eq!(m.tile(tx, ty + 1).n, t.s, "{spec}");
                }
            }
        }
    }
}
