//! Wang addressing in 3D: the key of a lattice point or cell `(i, j, k)` of the cube map or of
//! the infinite Wang solid, the 2D key scheme of [`crate::address`] extended by one axis.
//!
//! # Wang keys in 3D
//! Each axis is classified as in 2D (with the same band rules: [`Wang::zone_bounds`]): in the
//! *zone* of a face line at offset `d`, or *inner* at local index `l`. A key's component along
//! an axis is `h c + (d mod c)` for a zone axis and `h c + l` for an inner one, where the high
//! part `h` is
//!
//! | zone axes | what the content depends on | `h` per axis |
//! |---|---|---|
//! | none (inner) | the cube's map position `(col, row, layer)` | `(col, row, layer)` |
//! | one, `a` (a face zone) | the color `k` of that face | `0` on `a`, `k` on the other two |
//! | two or three (a cube edge or corner) | nothing: all alike | `(0, 0, 0)` |
//!
//! A cube edge is shared by four cubes that have no face in common, so with face colors its
//! content can depend on nothing (as a tile corner in 2D: "all corners are alike"). The local
//! parts (`key mod c`) tell which axes are zones, since zone offsets `d mod c` and inner indices
//! lie in disjoint ranges, so keys of different groups never collide; within a group the high
//! parts tell the face colors or map positions apart. Every key lies in `[0, K^2 c)^3`, and a
//! point of the solid has the key of the same point of the map cube with its face colors.

use crate::address::{Address3, MapColors, Reach, Wang};
use crate::error::Result;
use crate::hash::Divisor;
use crate::tiling::{CubeLayout, CubeMapping};

/// Where face colors come from: the map's own layout, or a cube mapping of the solid.
pub trait FaceColors: Sync + Send {
    /// Color of the face perpendicular to `axis` at face line `p[axis]`, beside cube `p` along
    /// the other two axes.
    fn face(&self, axis: usize, p: [i32; 3]) -> u32;
    /// Map position of the cube at `t`.
    fn map_cube(&self, t: [i32; 3]) -> [u32; 3];
    /// The cube layout (its color count and map side).
    fn layout(&self) -> CubeLayout;
}

/// The cube map itself: cube `t` of the map is the cube at map position `t mod K^2`.
#[derive(Debug, Clone)]
pub struct CubeMapColors {
    layout: CubeLayout,
    /// First color of each pair by Wei index: W of a column, N of a row, F of a layer.
    first: Vec<u32>,
    side: Divisor,
}

impl CubeMapColors {
    /// The map of the complete cube set in Wei's layout per axis.
    pub fn new(layout: CubeLayout) -> Self {
        let first = (0..layout.side()).map(|p| layout.wei().pair_at(p).0).collect();
        CubeMapColors { layout, first, side: Divisor::new(layout.side()) }
    }
}

impl FaceColors for CubeMapColors {
    #[inline]
    fn face(&self, axis: usize, p: [i32; 3]) -> u32 {
        self.first[self.side.div_rem(p[axis]).1 as usize]
    }
    #[inline]
    fn map_cube(&self, t: [i32; 3]) -> [u32; 3] {
        t.map(|q| self.side.div_rem(q).1 as u32)
    }
    fn layout(&self) -> CubeLayout {
        self.layout
    }
}

/// The infinite solid, colored by a cube mapping.
#[derive(Debug, Clone)]
pub struct SolidColors {
    layout: CubeLayout,
    mapping: CubeMapping,
}

impl SolidColors {
    /// The solid of cubes laid by `mapping`.
    pub fn new(mapping: CubeMapping) -> Self {
        let layout = CubeLayout::new(mapping.colors()).expect("mapping has a valid color count");
        SolidColors { layout, mapping }
    }
    /// The cube mapping that lays the solid.
    pub fn mapping(&self) -> &CubeMapping {
        &self.mapping
    }
}

impl FaceColors for SolidColors {
    #[inline]
    fn face(&self, axis: usize, p: [i32; 3]) -> u32 {
        self.mapping.face(axis, p)
    }
    #[inline]
    fn map_cube(&self, t: [i32; 3]) -> [u32; 3] {
        self.layout.position(self.mapping.cube(t))
    }
    fn layout(&self) -> CubeLayout {
        self.layout
    }
}

/// Wang addressing in 3D: the cube map when `C = CubeMapColors`, the solid when `C = SolidColors`.
#[derive(Debug, Clone)]
pub struct Wang3<C> {
    c: i32,
    lo: i32,
    hi: i32,
    band: u32,
    colors: C,
    div: Divisor,
}

/// Wang addressing of the cube map.
pub type WangCubeMap = Wang3<CubeMapColors>;
/// Wang addressing of the infinite solid.
pub type WangSolid = Wang3<SolidColors>;

impl<C: FaceColors> Wang3<C> {
    /// `cells_per_tile` lattice steps or cells per cube side; `band` as in 2D. The checks and
    /// their messages are the 2D addressing's (a cube face is a tile edge one axis up).
    pub fn new(colors: C, cells_per_tile: u32, band: u32, reach: Reach) -> Result<Self> {
        let flat = Wang::new(MapColors::new(colors.layout().wei()), cells_per_tile, band, reach)?;
        let (lo, hi) = flat.zone_bounds();
        let c = cells_per_tile;
        Ok(Wang3 { c: c as i32, lo: lo as i32, hi: hi as i32, band, colors, div: Divisor::new(c) })
    }
    /// The key zones' widths (as [`Wang::zone_bounds`]): local indices `< lo` take their key
    /// from the cube's own face line, those `>= cells_per_tile - hi` from the next one.
    pub fn zone_bounds(&self) -> (u32, u32) {
        (self.lo as u32, self.hi as u32)
    }
    /// Lattice steps or cells per cube side.
    pub fn cells_per_tile(&self) -> u32 {
        self.c as u32
    }
    /// The band in lattice lines or cells.
    pub fn band(&self) -> u32 {
        self.band
    }
    /// Where the face colors come from.
    pub fn colors(&self) -> &C {
        &self.colors
    }

    /// Along one axis: `(zone, line or tile, local part of the key)`.
    #[inline(always)]
    fn axis(&self, i: i32) -> (bool, i32, i32) {
        let (tile, l) = self.div.div_rem(i);
        if l < self.lo {
            (true, tile, l)
        } else if l >= self.c - self.hi {
            // Offset l - c from the next face line; its key part is (l - c) mod c = l.
            (true, tile + 1, l)
        } else {
            (false, tile, l)
        }
    }
}

impl<C: FaceColors> Address3 for Wang3<C> {
    #[inline]
    fn key(&self, i: i32, j: i32, k: i32) -> [i32; 3] {
        let axes = [self.axis(i), self.axis(j), self.axis(k)];
        let zones = axes.iter().filter(|a| a.0).count();
        let high = match zones {
            0 => self.colors.map_cube(axes.map(|a| a.1)).map(|h| h as i32),
            1 => {
                let a = axes.iter().position(|a| a.0).expect("one zone axis");
                // The face line along `a`, the cube along the other two axes.
                let color = self.colors.face(a, axes.map(|a| a.1)) as i32;
                let mut h = [color; 3];
                h[a] = 0;
                h
            }
            _ => [0; 3],
        };
        [0, 1, 2].map(|a| high[a] * self.c + axes[a].2)
    }

    fn key_extent(&self) -> Option<u32> {
        Some(self.colors.layout().side() * self.c as u32)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tiling::MappingSpec;
    use std::collections::HashMap;

    /// Which group a point belongs to, told from the index itself (not from `key`).
    fn group<C: FaceColors>(w: &Wang3<C>, p: [i32; 3]) -> String {
        let (c, lo, hi) = (w.c, w.lo, w.hi);
        let cls = p.map(|i| {
            let (t, l) = (i.div_euclid(c), i.rem_euclid(c));
            if l < lo {
                (true, t, l)
            } else if l >= c - hi {
                (true, t + 1, l - c)
            } else {
                (false, t, l)
            }
        });
        let z: Vec<usize> = (0..3).filter(|&a| cls[a].0).collect();
        let locals = cls.map(|a| a.2);
        match z.len() {
            0 => format!("I{:?}:{locals:?}", w.colors.map_cube(cls.map(|a| a.1))),
            1 => format!("F{}{}:{locals:?}", z[0], w.colors.face(z[0], cls.map(|a| a.1))),
            _ => format!("E{z:?}:{locals:?}"),
        }
    }

    /// Over the whole cube-map lattice distinct groups get distinct keys and each group one
    /// key, all within the extent: K = 2 and 3, several cell counts, every legal band.
    #[test]
    fn keys_never_collide_between_groups() {
        for (k, cs) in [(2u32, &[1u32, 2, 3, 5][..]), (3, &[2, 3][..])] {
            for &c in cs {
                for reach in [Reach::Lattice { rows: 0 }, Reach::Cells { cells: 1 }] {
                    for band in 0..=c / 2 {
                        let colors = CubeMapColors::new(CubeLayout::new(k).unwrap());
                        let Ok(w) = Wang3::new(colors, c, band, reach) else { continue };
                        let n = (k * k * c) as i32;
                        let ext = w.key_extent().unwrap() as i32;
                        let mut by_key: HashMap<[i32; 3], String> = HashMap::new();
                        let mut groups = std::collections::HashSet::new();
                        for z in 0..=n {
                            for y in 0..=n {
                                for x in 0..=n {
                                    let key = w.key(x, y, z);
                                    assert!(key.iter().all(|&q| (0..ext).contains(&q)), "{key:?} outside {ext}");
                                    let g = group(&w, [x, y, z]);
                                    groups.insert(g.clone());
                                    if let Some(prev) = by_key.insert(key, g.clone()) {
                                        assert_eq!(prev, g, "K={k} c={c} band={band} {reach:?}: {key:?} shared");
                                    }
                                }
                            }
                        }
                        assert_eq!(groups.len(), by_key.len(), "one key a group");
                    }
                }
            }
        }
    }

    /// Every point of a cube of the solid, out to its band, has the key of the same point of the
    /// map cube with its faces (invariant 1's addressing side); read at the wrong map position
    /// (a mutation) the keys differ.
    #[test]
    fn solid_keys_are_the_map_keys() {
        for (spec, k) in [("pcg", 2), ("md5", 3), ("perm:16", 2)] {
            for (c, band, reach) in [
                (4u32, 0, Reach::Lattice { rows: 0 }),
                (6, 1, Reach::Lattice { rows: 1 }),
                (5, 2, Reach::Cells { cells: 1 }),
            ] {
                let m = CubeMapping::new(&spec.parse::<MappingSpec>().unwrap(), k, 5).unwrap();
                let solid = Wang3::new(SolidColors::new(m.clone()), c, band, reach).unwrap();
                let layout = CubeLayout::new(k).unwrap();
                let map = Wang3::new(CubeMapColors::new(layout), c, band, reach).unwrap();
                let (c, r) = (c as i32, band as i32);
                let last = match reach {
                    Reach::Lattice { .. } => c + r,
                    Reach::Cells { .. } => c + r - 1,
                };
                let mut wrong = 0;
                for t in [[0, 0, 0], [-3, 7, 2], [1000, -999, 5], [5, 5, -40]] {
                    let p = layout.position(m.cube(t)).map(|q| q as i32);
                    for dz in -r..=last {
                        for dy in -r..=last {
                            for dx in -r..=last {
                                let d = [dx, dy, dz];
                                let s = solid.key(t[0] * c + dx, t[1] * c + dy, t[2] * c + dz);
                                let want = map.key(p[0] * c + d[0], p[1] * c + d[1], p[2] * c + d[2]);
                                assert_eq!(s, want, "{spec} cube {t:?} at {d:?}");
                                wrong += (s != map.key((p[0] + 1) * c + dx, p[1] * c + dy, p[2] * c + dz)) as u32;
                            }
                        }
                    }
                }
                assert!(wrong > 0, "the mutation must be seen");
            }
        }
    }

    #[test]
    fn refuses_bands_the_cube_cannot_hold() {
        let colors = || CubeMapColors::new(CubeLayout::new(2).unwrap());
        let e = Wang3::new(colors(), 4, 0, Reach::Cells { cells: 1 }).unwrap_err().to_string();
        assert!(e.contains("band 0") && e.contains("at least 1"), "{e}");
        let e = Wang3::new(colors(), 4, 2, Reach::Lattice { rows: 0 }).unwrap_err().to_string();
        assert!(e.contains("band 2") && e.contains("at most 1"), "{e}");
    }
}
