//! Wang cubes: the tiling in 3D (the paper's §3 construction with faces for edges).
//!
//! A cube has six face colors, W/E across x, N/S across y, F/B across z. The complete set of
//! `K^6` cubes sits in one `K^2 x K^2 x K^2` map in Wei's layout along each axis: the cube
//! `(W, E, N, S, F, B)` at `(P(W, E), P(N, S), P(F, B)`, so neighbours in the map share their
//! faces, across the wrap-around too ([`WeiLayout`]'s cycle of pairs).
//!
//! A [`CubeMapping`] colors the three face lattices of the infinite solid: `face(a, p)` is the
//! color of the face perpendicular to axis `a` at face line `p[a]`, beside cube `p` on the other
//! two axes. Cube `(tx, ty, tz)` has `W = face(0, (tx, ty, tz))`, `E = face(0, (tx + 1, ty, tz))`,
//! and so on. The hashes extend the 2D mappings (32-bit unsigned arithmetic only): pcg hashes
//! `(x, y, z, seed)` with pcg4d and takes component `a` for axis `a` (2D: pcg3d of
//! `(x, y, seed)`, component x or y); md5 hashes the same four words; perm:N nests Wei's table
//! lookup once more, first along the axis across which a cube's two faces of that orientation lie.

use super::layout::WeiLayout;
use super::mapping::{hash_color, MappingSpec};
use crate::error::{Error, Result};
use crate::hash::{md5_words, mix_seed, pcg4d, permutation, wrap};
use std::sync::Arc;

/// The six face colors of a Wang cube.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Cube {
    /// West face (low x).
    pub w: u32,
    /// East face (high x).
    pub e: u32,
    /// North face (low y).
    pub n: u32,
    /// South face (high y).
    pub s: u32,
    /// Front face (low z).
    pub f: u32,
    /// Back face (high z).
    pub b: u32,
}

impl Cube {
    /// The colors of the two faces across `axis` (0 x, 1 y, 2 z): low, high.
    pub fn faces(&self, axis: usize) -> (u32, u32) {
        match axis {
            0 => (self.w, self.e),
            1 => (self.n, self.s),
            _ => (self.f, self.b),
        }
    }
}

/// Wei's layout extended to 3D: one pair numbering per axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CubeLayout {
    wei: WeiLayout,
}

impl CubeLayout {
    /// The layout for `colors` face colors (2 to [`super::MAX_COLORS`]).
    pub fn new(colors: u32) -> Result<Self> {
        Ok(CubeLayout { wei: WeiLayout::new(colors)? })
    }
    /// Face colors `K`.
    pub fn colors(&self) -> u32 {
        self.wei.colors()
    }
    /// Cubes per map side: `K^2`.
    pub fn side(&self) -> u32 {
        self.wei.side()
    }
    /// The pair numbering along each axis.
    pub fn wei(&self) -> WeiLayout {
        self.wei
    }
    /// Map position `(col, row, layer)` of a cube.
    pub fn position(&self, c: Cube) -> [u32; 3] {
        [self.wei.pair_index(c.w, c.e), self.wei.pair_index(c.n, c.s), self.wei.pair_index(c.f, c.b)]
    }
    /// The cube at map position `p`.
    pub fn cube_at(&self, p: [u32; 3]) -> Cube {
        let [(w, e), (n, s), (f, b)] = p.map(|q| self.wei.pair_at(q));
        Cube { w, e, n, s, f, b }
    }
    /// Every cube of the complete set with its map position, x fastest.
    pub fn cubes(&self) -> Vec<([u32; 3], Cube)> {
        let side = self.side();
        let mut v = Vec::with_capacity(side.pow(3) as usize);
        for l in 0..side {
            for r in 0..side {
                for c in 0..side {
                    v.push(([c, r, l], self.cube_at([c, r, l])));
                }
            }
        }
        v
    }
}

/// The mappings that have a 3D form, for messages.
pub const CUBE_MAPPING_HELP: &str =
    "accepted for Wang cubes: pcg, md5, perm:N (N a multiple of the color count, 2..=65536)";

/// A tile mapping of the infinite solid: the colors of its face lattices.
#[derive(Debug, Clone)]
pub struct CubeMapping {
    k: u32,
    seed: u32,
    kind: Kind,
}

#[derive(Debug, Clone)]
enum Kind {
    Pcg,
    Md5,
    /// One table per face orientation (x, y, z).
    Perm(Arc<[Vec<u32>; 3]>),
}

impl CubeMapping {
    /// The mapping `spec` of `colors` face colors, seeded with `seed` (through [`mix_seed`], as
    /// in 2D). bbs and stochastic have no 3D form and are refused.
    pub fn new(spec: &MappingSpec, colors: u32, seed: u32) -> Result<Self> {
        WeiLayout::new(colors)?;
        let k = colors;
        let seed = mix_seed(seed);
        let kind = match *spec {
            MappingSpec::Pcg => Kind::Pcg,
            MappingSpec::Md5 => Kind::Md5,
            MappingSpec::Perm { n } => {
                if !(2..=65536).contains(&n) || n % k != 0 {
                    return Err(Error::invalid(
                        "permutation table size",
                        n,
                        format!("accepted: 2..=65536 and a multiple of the color count {k}, so every color is equally frequent"),
                    ));
                }
                // Streams 201.. are the cube tables' (2D uses 101 and 102).
                Kind::Perm(Arc::new([0, 1, 2].map(|a| permutation(n, seed, 201 + a))))
            }
            MappingSpec::Bbs { .. } | MappingSpec::Stochastic { .. } => {
                return Err(Error::invalid("tile mapping", format!("'{spec}' for Wang cubes"), CUBE_MAPPING_HELP))
            }
        };
        Ok(CubeMapping { k, seed, kind })
    }

    /// Face colors `K`.
    pub fn colors(&self) -> u32 {
        self.k
    }
    /// The seed the hashes take (the user seed through [`mix_seed`]).
    pub fn hash_seed(&self) -> u32 {
        self.seed
    }
    /// The x-, y- and z-face tables of a `perm:N` mapping.
    pub fn perm_tables(&self) -> Option<&[Vec<u32>; 3]> {
        match &self.kind {
            Kind::Perm(t) => Some(t),
            _ => None,
        }
    }

    /// Color of the face perpendicular to `axis` at face line `p[axis]`, beside cube `p` along
    /// the other two axes.
    #[inline]
    pub fn face(&self, axis: usize, p: [i32; 3]) -> u32 {
        let k = self.k;
        match &self.kind {
            Kind::Pcg => hash_color(pcg4d([p[0] as u32, p[1] as u32, p[2] as u32, self.seed])[axis], k),
            Kind::Md5 => hash_color(md5_words([p[0] as u32, p[1] as u32, p[2] as u32, self.seed])[axis], k),
            Kind::Perm(t) => {
                // First along the axis across which a cube's two faces of this orientation lie
                // (as in 2D, so opposite faces come from entries a varying distance apart).
                let (tab, n) = (&t[axis], t[axis].len() as u32);
                let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
                let first = tab[wrap(p[axis], n) as usize];
                let second = tab[((first + wrap(p[b], n)) % n) as usize];
                tab[((second + wrap(p[c], n)) % n) as usize] % k
            }
        }
    }

    /// The cube laid at `t`.
    #[inline]
    pub fn cube(&self, t: [i32; 3]) -> Cube {
        let next = |a: usize| {
            let mut q = t;
            q[a] = q[a].wrapping_add(1);
            q
        };
        let (w, n, f) = match self.kind {
            // One hash gives the three faces a cube owns (its W, N and F).
            Kind::Pcg => {
                let h = pcg4d([t[0] as u32, t[1] as u32, t[2] as u32, self.seed]);
                (hash_color(h[0], self.k), hash_color(h[1], self.k), hash_color(h[2], self.k))
            }
            _ => (self.face(0, t), self.face(1, t), self.face(2, t)),
        };
        Cube { w, e: self.face(0, next(0)), n, s: self.face(1, next(1)), f, b: self.face(2, next(2)) }
    }

    /// The period of the pattern in cubes along every axis, where it has one below 2^32.
    pub fn period(&self) -> Option<u64> {
        match &self.kind {
            Kind::Perm(t) => Some(t[0].len() as u64),
            Kind::Pcg | Kind::Md5 => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn complete_set_once_each() {
        for k in 2..=3 {
            let l = CubeLayout::new(k).unwrap();
            let cubes = l.cubes();
            assert_eq!(cubes.len() as u32, k.pow(6));
            let set: HashSet<Cube> = cubes.iter().map(|c| c.1).collect();
            assert_eq!(set.len() as u32, k.pow(6));
            for (p, c) in cubes {
                assert_eq!(l.position(c), p);
            }
        }
    }

    /// Every pair of neighbours in the map (the wrap-around included) shares its face.
    #[test]
    fn map_neighbours_share_faces() {
        for k in 2..=4 {
            let l = CubeLayout::new(k).unwrap();
            let side = l.side();
            for (p, c) in l.cubes() {
                for a in 0..3 {
                    let mut q = p;
                    q[a] = (q[a] + 1) % side;
                    assert_eq!(c.faces(a).1, l.cube_at(q).faces(a).0, "K={k} at {p:?} axis {a}");
                }
            }
        }
    }

    /// Neighbouring cubes of the solid share faces, for every mapping.
    #[test]
    fn solid_neighbours_share_faces() {
        for spec in ["pcg", "md5", "perm:32"] {
            let m = CubeMapping::new(&spec.parse().unwrap(), 2, 9).unwrap();
            for t in [[0, 0, 0], [-5, 3, 7], [100, -100, 31], [i32::MAX, 0, -1]] {
                let c = m.cube(t);
                for a in 0..3 {
                    let mut q = t;
                    q[a] = q[a].wrapping_add(1);
                    assert_eq!(c.faces(a).1, m.cube(q).faces(a).0, "{spec} {t:?} axis {a}");
                    assert_eq!(c.faces(a).0, m.face(a, t));
                }
            }
        }
    }

    /// Invariant 4 in 3D: over 32^3 cubes every one of the 64 (K = 2) appears with frequency
    /// `K^-6` (chi-square with 63 degrees of freedom below 103.4, p = 0.001), for every mapping
    /// and two seeds; a mapping that ties the E face to the W face (a mutant) fails. perm:N is
    /// held to its predicted frequencies: a cube's opposite faces are distinct entries of one
    /// permutation, so they are equal with probability `(N/K - 1)/(N - 1)` (docs/design.md,
    /// "Tile mappings"), per axis; over one period (N^3 cubes) that bias is visible in 3D.
    #[test]
    fn cube_frequencies_are_uniform() {
        let l = CubeLayout::new(2).unwrap();
        let chi2 = |cube: &dyn Fn([i32; 3]) -> Cube, side: i32, p_equal: f64| {
            let mut counts = [0u32; 64];
            for z in 0..side {
                for y in 0..side {
                    for x in 0..side {
                        let [c, r, s] = l.position(cube([x - 7, y + 3, z]));
                        counts[(c + 4 * r + 16 * s) as usize] += 1;
                    }
                }
            }
            let total = (side as f64).powi(3);
            let mut x2 = 0.0;
            for (i, &n) in counts.iter().enumerate() {
                let c = l.cube_at([i as u32 % 4, i as u32 / 4 % 4, i as u32 / 16]);
                let p: f64 = (0..3)
                    .map(|a| {
                        let (lo, hi) = c.faces(a);
                        if lo == hi {
                            p_equal / 2.0
                        } else {
                            (1.0 - p_equal) / 2.0
                        }
                    })
                    .product();
                x2 += (n as f64 - total * p).powi(2) / (total * p);
            }
            x2
        };
        for spec in ["pcg", "md5", "perm:32", "perm:48"] {
            let spec: MappingSpec = spec.parse().unwrap();
            for seed in [1, 77] {
                let m = CubeMapping::new(&spec, 2, seed).unwrap();
                let (side, p_equal) = match spec {
                    MappingSpec::Perm { n } => (n as i32, (n as f64 / 2.0 - 1.0) / (n as f64 - 1.0)),
                    _ => (32, 0.5),
                };
                let x = chi2(&|t| m.cube(t), side, p_equal);
                assert!(x < 103.4, "{spec} seed {seed}: chi-square {x:.1}");
            }
        }
        let m = CubeMapping::new(&MappingSpec::Pcg, 2, 1).unwrap();
        let x = chi2(&|t| Cube { e: m.cube(t).w, ..m.cube(t) }, 32, 0.5);
        assert!(x > 1000.0, "the mutant must fail: {x:.1}");
    }

    /// perm:N repeats every N cubes along each axis and not at N / 2.
    #[test]
    fn perm_period_is_n() {
        let m = CubeMapping::new(&MappingSpec::Perm { n: 16 }, 2, 3).unwrap();
        assert_eq!(m.period(), Some(16));
        let mut half = 0;
        for t in [[0, 0, 0], [3, -7, 5], [-20, 11, 2]] {
            for a in 0..3 {
                let (mut q, mut h) = (t, t);
                q[a] += 16;
                h[a] += 8;
                assert_eq!(m.cube(q), m.cube(t));
                half += (m.cube(h) != m.cube(t)) as u32;
            }
        }
        assert!(half > 0);
    }

    #[test]
    fn rejects_mappings_without_a_3d_form() {
        for spec in ["bbs", "stochastic:4x4"] {
            let e = CubeMapping::new(&spec.parse().unwrap(), 2, 0).unwrap_err().to_string();
            assert!(e.contains("Wang cubes") && e.contains("pcg, md5, perm:N"), "{e}");
        }
        let e = CubeMapping::new(&MappingSpec::Perm { n: 32 }, 3, 0).unwrap_err().to_string();
        assert!(e.contains("32") && e.contains("multiple"), "{e}");
        assert!(CubeMapping::new(&MappingSpec::Pcg, 1, 0).is_err());
    }
}
